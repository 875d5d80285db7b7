"""Standing duration of HBC against baselines on the same model, cost and seeded start states:
passive (no muscle control), posture hold (the low-level controller tracking the natural
posture, no planner) and SAC. Duration = time until a fall starts, or the trial's limit."""

from __future__ import annotations

import sys
import time

from . import records
from .config import effective_config
from .errors import ConfigError
from .model import Condition, build
from .simulate import summarise
from .trial import Progress, run_trial

CONTROLLERS = ("hbc", "posture", "passive", "sac")


def evaluate(controller: str, model_name: str, model_path, seeds: list[int], duration: float, values: dict | None,
             out, policy=None, sac_settings=None, log=sys.stderr) -> list[dict]:
    """Seeded trials of one controller, written as a trial table (no frames)."""
    if controller not in CONTROLLERS:
        raise ConfigError(f"unknown baseline controller {controller!r} (known: {', '.join(CONTROLLERS)})")
    model, profile, applied = build(model_name, model_path)
    config = effective_config(profile.raw.get("settings"), values)
    condition = Condition(controller)
    rows, start = [], time.perf_counter()
    for n, seed in enumerate(seeds, 1):
        if controller == "sac":
            from .rl import SacPolicy

            controls = SacPolicy(policy, model, profile, sac_settings)
        else:
            controls = controller
        log.write(f"{controller} trial {n}/{len(seeds)}: seed {seed}\n")
        result = run_trial(model, profile, config, seed, duration, Progress(duration, stream=log, every=10.0),
                           controls=controls)
        rows.append(summarise(result, profile, condition, applied, seed, duration, config))
        wall = time.perf_counter() - start
        log.write(f"{controller} trial {n}/{len(seeds)} seed {seed}: {rows[-1]['outcome']}, standing "
                  f"{rows[-1]['standing_time']:.2f} s; {wall:.0f} s wall, ETA {wall / n * (len(seeds) - n):.0f} s\n")
        log.flush()
    records.write_atomic(records.trial_table(rows), out)
    return rows
