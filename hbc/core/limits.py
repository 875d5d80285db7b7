"""The range of every number hbc takes, in one table: the CLI's options, the settings
(hbc/core/config.py) and the study configs' values are each checked against it before any compute.
The bounds are finite and generous (far above what the studies use) so that a typo (`1e8`
particles, a NaN push) is one line at once instead of a memory error or hours of compute
after the model has loaded. README, "Limits", lists them.
"""

from __future__ import annotations

import math
import os
import shutil
from pathlib import Path

from hbc.core.errors import ConfigError, HbcError

# s: a trial's first ~30 ms are the body settling onto the floor (placed 0.5 mm above it, the
# heels and toes come into contact and the CoM comes over the support polygon); a shorter
# trial would be judged a fall at 0 s
MIN_DURATION = 0.05
QUERY_TIMEOUT = 300.0  # s, hbc query's default
QUERY_MEMORY_MB = 4096  # hbc query's default

# kind -> (low, high, low_inclusive, unit)
RANGES: dict[str, tuple[float, float, bool, str]] = {
    "duration": (MIN_DURATION, 3600.0, True, "s"),  # a trial
    "evaluation_duration": (0.0, 3600.0, False, "s"),  # a tuning candidate's trials (no record made)
    "time": (0.0, 3600.0, True, "s"),  # a moment of a trial (a push, a rendered frame)
    "push_force": (0.0, 10_000.0, True, "N"),  # about 13 body weights
    "curve_push_force": (0.0, 10_000.0, False, "N"),  # a push-recovery curve's level
    "push_duration": (0.0, 10.0, False, "s"),
    "particles": (1, 1024, True, ""),
    "iterations": (1, 100, True, ""),
    "horizon": (0.0, 5.0, False, "s"),
    "execution": (0.0, 5.0, False, "s"),
    "rollout_timestep": (0.0, 0.1, False, "s"),
    "terminal_time": (0.0, 60.0, True, "s"),
    "temperature": (0.0, 1e6, False, ""),
    "sigma_scale": (0.0, 100.0, False, ""),
    "gain": (0.0, 1e7, True, ""),  # the low-level controller's kp, kd
    "weight": (0.0, 1e6, True, ""),  # a cost term's weight
    "frame_rate": (0.0, 10_000.0, False, "Hz"),
    "fps": (0.0, 240.0, False, "frames/s"),
    "image_pixels": (16, 8192, True, "pixels"),
    "trials": (0, 100_000, True, ""),  # of a condition
    "some_trials": (1, 100_000, True, ""),  # the baselines', a tuning evaluation's, a push-curve level's
    "examples": (0, 1000, True, ""),  # trials drawn in a figure
    "trials_per_shard": (1, 10_000, True, ""),
    "threads_per_trial": (1, 256, True, ""),
    "iterations_bo": (1, 100_000, True, ""),
    "workers": (1, 256, True, ""),
    "query_timeout": (0.0, 86_400.0, False, "s"),
    "query_rows": (1, 1_000_000, True, "rows"),
    # learned baselines (hbc/baselines/sac.py, hbc/baselines/dynsyn.py): a 100,000-transition replay buffer is
    # about 390 MB of checkpoint, so 10^7 is about 40 GB
    "decisions": (1, 10**9, True, ""),
    "buffer_size": (1, 10**7, True, "transitions"),
    "batch_size": (1, 65_536, True, ""),
    "gradient_steps": (1, 10_000, True, ""),
    "layer_width": (1, 4096, True, ""),
    "learning_rate": (0.0, 1.0, False, ""),
    "bonus": (0.0, 1e6, True, ""),
    "seed": (0, 2**31 - 1, True, ""),
    # the hip exoskeleton (hbc/model/device.py)
    "torque": (0.0, 1000.0, True, "N·m"),
    "angle": (0.0, 3.15, True, "rad"),
    "share": (0.0, 1.0, True, ""),
    "positive_share": (0.0, 1.0, False, ""),
    "query_memory_mb": (64, 1 << 20, True, "MB"),
}


# why a low bound is where it is, where that is not obvious
REASONS = {"duration": "the body settles onto the floor over its first ~30 ms"}


def _describe(kind: str) -> str:
    low, high, inclusive, unit = RANGES[kind]
    unit = f" {unit}" if unit else ""
    return f"in {'[' if inclusive else '('}{low:g}, {high:g}]{unit}"


def check_range(key: str, value, kind: str, error=ConfigError, label: str = "bad value"):
    """value if it is a finite number in RANGES[kind], else error naming key and the range."""
    low, high, inclusive, _ = RANGES[kind]
    integral = isinstance(low, int) and isinstance(high, int)
    ok_type = not isinstance(value, bool) and isinstance(value, (int, float))
    if integral and ok_type and isinstance(value, float) and not value.is_integer():
        ok_type = False
    if not ok_type or not math.isfinite(value) or not (low <= value if inclusive else low < value) or value > high:
        what = "an integer" if integral else "a finite number"
        sep = " " if key.startswith("--") else "="  # an option as typed, a setting as written
        why = f" ({REASONS[kind]})" if kind in REASONS else ""
        raise error(f"{label} {key}{sep}{value!r}: must be {what} {_describe(kind)}{why}")
    return value


def check_threads(key: str, value: int, error=ConfigError, label: str = "bad value") -> int:
    """Rollout threads: 0 (all of this machine's cores) up to its cores."""
    cores = os.cpu_count() or 1
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= cores:
        raise error(f"{label} {key}={value!r}: must be 0 (all cores) to this machine's {cores} cores")
    return value


# MB of the frames files per simulated second at 500 Hz, rounded up from a 0.5 s trial's frames
# file (`hbc simulate --seed 1 --duration 0.5`: 0.78 MB on MyoFullBody, 0.90 MB on
# MS-Human-700; a 5 s study's frames store 1.39 MB a second, docs/data.md); a model of a
# user's own is taken at MS-Human-700's figure
FRAMES_MB_PER_SIM_S = {"myofullbody": 1.6, "ms-human-700": 1.9}
OTHER_MODEL_FRAMES_MB_PER_SIM_S = 1.9


def frames_megabytes(model_name: str, sim_seconds: float, stored_frame_rate: float = 500.0) -> float:
    per_second = FRAMES_MB_PER_SIM_S.get(model_name, OTHER_MODEL_FRAMES_MB_PER_SIM_S)
    return per_second * sim_seconds * stored_frame_rate / 500.0


def check_disk(folder: str | Path, megabytes: float, what: str) -> None:
    """HbcError unless the file system of `folder` (or its nearest existing parent) has room
    for `megabytes`."""
    path = Path(folder).absolute()
    while not path.exists() and path != path.parent:
        path = path.parent
    free = shutil.disk_usage(path).free / 1e6
    if megabytes > free:
        raise HbcError(f"{what} would write about {megabytes / 1e3:.1f} GB of frames; {path} has "
                       f"{free / 1e3:.1f} GB free")
