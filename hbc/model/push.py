"""Seeded pushes: horizontal forces on one body, unknown to the planner."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hbc.core.errors import ConfigError
from hbc.core.limits import check_range

# a push's direction relative to the body's forward direction (the profile's `forward`)
DIRECTIONS = {"forward": 0.0, "left": 0.5 * np.pi, "backward": np.pi, "right": -0.5 * np.pi}


@dataclass(frozen=True)
class Push:
    """`force` newtons for `duration` seconds at each of `times`, horizontal: in a direction
    drawn from the trial's seed (its own stream: the rest of the trial is unchanged), or one
    of DIRECTIONS relative to where the body faces."""

    times: tuple[float, ...]
    force: float
    duration: float
    body: str = "pelvis"  # a profile body key (pelvis, head) or a body name of the model
    direction: str = "random"

    @classmethod
    def from_spec(cls, where: str, spec: dict) -> "Push":
        known = ("times", "force", "duration", "body", "direction")
        unknown = set(spec) - set(known)
        if unknown:
            raise ConfigError(f"unknown config key {where}.{sorted(unknown)[0]} (known: {', '.join(known)})")
        times = spec.get("times", [])
        if not isinstance(times, (list, tuple)) or not times or "force" not in spec or "duration" not in spec:
            raise ConfigError(f"bad config value {where}: needs times (a list of s, at least one), force (N), "
                              "duration (s)")
        bad = "bad config value"
        times = tuple(float(check_range(f"{where}.times", t, "time", label=bad)) for t in times)
        force = float(check_range(f"{where}.force", spec["force"], "push_force", label=bad))
        duration = float(check_range(f"{where}.duration", spec["duration"], "push_duration", label=bad))
        direction = str(spec.get("direction", "random"))
        if direction != "random" and direction not in DIRECTIONS:
            raise ConfigError(f"bad config value {where}.direction={direction!r}: must be random, "
                              f"{', '.join(DIRECTIONS)}")
        return cls(times, force, duration, str(spec.get("body", "pelvis")), direction)

    def to_dict(self) -> dict:
        d = {"times": list(self.times), "force": self.force, "duration": self.duration, "body": self.body}
        return d if self.direction == "random" else {**d, "direction": self.direction}

    def directions(self, seed: int, forward=(1.0, 0.0)) -> np.ndarray:
        """Angle (rad, from world +x towards +y) of each push of a trial; forward: the
        direction the body faces on the ground (the profile's `forward`)."""
        if self.direction != "random":
            facing = np.arctan2(forward[1], forward[0])
            return np.full(len(self.times), facing + DIRECTIONS[self.direction])
        rng = np.random.default_rng([seed, 0x5057])
        return rng.uniform(0.0, 2 * np.pi, len(self.times))

    def schedule(self, seed: int, forward=(1.0, 0.0)) -> list[tuple[float, float, np.ndarray]]:
        """(start, end, world force vector) of each push."""
        return [(t, t + self.duration, self.force * np.array([np.cos(a), np.sin(a), 0.0]))
                for t, a in zip(self.times, self.directions(seed, forward))]
