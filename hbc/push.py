"""Seeded pushes: horizontal forces on one body, unknown to the planner."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ConfigError


@dataclass(frozen=True)
class Push:
    """`force` newtons for `duration` seconds at each of `times`, in a horizontal direction
    drawn from the trial's seed (its own stream: the rest of the trial is unchanged)."""

    times: tuple[float, ...]
    force: float
    duration: float
    body: str = "pelvis"  # a profile body key (pelvis, head) or a body name of the model

    @classmethod
    def from_spec(cls, where: str, spec: dict) -> "Push":
        unknown = set(spec) - {"times", "force", "duration", "body"}
        if unknown:
            raise ConfigError(f"unknown config key {where}.{sorted(unknown)[0]} (known: times, force, duration, body)")
        try:
            times = tuple(float(t) for t in spec.get("times", []))
            force, duration = float(spec["force"]), float(spec["duration"])
        except (KeyError, TypeError, ValueError) as e:
            raise ConfigError(f"bad config value {where}: needs times (list of s), force (N), duration (s): {e}") from None
        if not times or min(times) < 0 or force < 0 or duration <= 0:
            raise ConfigError(f"bad config value {where}: times must be >= 0 (at least one), force >= 0, duration > 0")
        return cls(times, force, duration, str(spec.get("body", "pelvis")))

    def to_dict(self) -> dict:
        return {"times": list(self.times), "force": self.force, "duration": self.duration, "body": self.body}

    def directions(self, seed: int) -> np.ndarray:
        """Angle (rad, from world +x towards +y) of each push of a trial."""
        rng = np.random.default_rng([seed, 0x5057])
        return rng.uniform(0.0, 2 * np.pi, len(self.times))

    def schedule(self, seed: int) -> list[tuple[float, float, np.ndarray]]:
        """(start, end, world force vector) of each push."""
        return [(t, t + self.duration, self.force * np.array([np.cos(a), np.sin(a), 0.0]))
                for t, a in zip(self.times, self.directions(seed))]
