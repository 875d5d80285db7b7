import numpy as np

from hbc.control.mppi import MPPI
from hbc.core.config import PlannerConfig


def test_mppi_finds_the_minimum_of_a_quadratic():
    target = np.array([0.3, -0.2, 0.1, 0.05])
    cfg = PlannerConfig(particles=32, iterations=40, top_k=8, temperature=0.05, sigma_min=0.05)
    mppi = MPPI(cfg, np.full(4, 0.3), np.full(4, -1.0), np.full(4, 1.0), np.random.default_rng(0))
    plan = mppi.optimise(lambda z: ((z - target) ** 2).sum(axis=1), np.zeros(4))
    np.testing.assert_allclose(plan.mean, target, atol=0.01)
    assert plan.sigma.max() < 0.1
    assert plan.best_cost < 1e-3


def test_samples_stay_in_bounds_and_failed_rollouts_lose():
    cfg = PlannerConfig(particles=16, iterations=5, top_k=4)
    mppi = MPPI(cfg, np.full(2, 1.0), np.array([-0.1, -0.1]), np.array([0.1, 0.1]), np.random.default_rng(1))
    seen = []

    def cost(z):
        seen.append(z.copy())
        c = (z ** 2).sum(axis=1)
        c[z[:, 0] > 0] = np.inf  # diverged particles
        return c

    plan = mppi.optimise(cost, np.zeros(2))
    allz = np.concatenate(seen)
    assert allz.min() >= -0.1 and allz.max() <= 0.1
    assert plan.mean[0] <= 0


def test_same_seed_same_plan():
    cfg = PlannerConfig(particles=8, iterations=3, top_k=3)
    f = lambda z: np.abs(z - 0.2).sum(axis=1)
    a = MPPI(cfg, np.ones(3), -np.ones(3), np.ones(3), np.random.default_rng(5)).optimise(f, np.zeros(3))
    b = MPPI(cfg, np.ones(3), -np.ones(3), np.ones(3), np.random.default_rng(5)).optimise(f, np.zeros(3))
    np.testing.assert_array_equal(a.mean, b.mean)
