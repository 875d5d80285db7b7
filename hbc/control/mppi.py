"""MPPI over target joint coordinates (the paper's Algorithm 1, lines 3-9)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from hbc.core.config import PlannerConfig


@dataclass
class Plan:
    mean: np.ndarray
    sigma: np.ndarray
    best_cost: float
    weights: np.ndarray  # (n,) softmax weights of the last iteration's samples (0 outside the top-k)


class MPPI:
    """Sample z ~ N(μ, σ) within bounds, score, move μ and σ to the weighted top-k."""

    def __init__(self, config: PlannerConfig, sigma0: np.ndarray, lower: np.ndarray,
                 upper: np.ndarray, rng: np.random.Generator):
        self.config = config
        self.sigma0 = np.asarray(sigma0, float) * config.sigma_scale
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.rng = rng

    def sample(self, mean: np.ndarray, sigma: np.ndarray) -> np.ndarray:
        n = self.config.particles
        z = mean + sigma * self.rng.standard_normal((n, len(mean)))
        if self.config.include_mean:
            z[0] = mean
        return np.clip(z, self.lower, self.upper)

    def draw(self, mean: np.ndarray, sigma: np.ndarray) -> np.ndarray:
        """One target z* ~ N(μ, σ) within the bounds (Algorithm 1, line 10)."""
        return np.clip(mean + sigma * self.rng.standard_normal(len(mean)), self.lower, self.upper)

    def update(self, z: np.ndarray, costs: np.ndarray):
        k = self.config.top_k
        finite = np.where(np.isfinite(costs), costs, np.inf)
        top = np.argsort(finite, kind="stable")[:k]
        c = finite[top]
        if not np.isfinite(c[0]):
            return None
        c = np.where(np.isfinite(c), c, c[0] + 1e3 * self.config.temperature)
        w = np.exp(-(c - c[0]) / self.config.temperature)
        w /= w.sum()
        mean = w @ z[top]
        sigma = np.sqrt(w @ (z[top] - mean) ** 2)
        weights = np.zeros(len(z))
        weights[top] = w
        return mean, sigma, top[0], weights

    def optimise(self, cost_fn: Callable[[np.ndarray], np.ndarray], mean: np.ndarray,
                 sigma: np.ndarray | None = None) -> Plan:
        mean = np.clip(np.asarray(mean, float), self.lower, self.upper)
        sigma = self.sigma0.copy() if sigma is None else np.asarray(sigma, float)
        floor = self.config.sigma_min * self.sigma0
        best_cost = np.inf
        weights = np.zeros(self.config.particles)
        for _ in range(self.config.iterations):
            z = self.sample(mean, sigma)
            costs = np.asarray(cost_fn(z), float)
            upd = self.update(z, costs)
            if upd is None:
                break
            mean, sigma, i, weights = upd
            sigma = np.maximum(sigma, floor)
            best_cost = min(best_cost, float(costs[i]))
        return Plan(mean=mean, sigma=sigma, best_cost=best_cost, weights=weights)
