"""Standing duration of HBC against baselines on the same model, cost and seeded start states:
passive (no muscle control), posture hold (the low-level controller tracking the natural
posture, no planner), SAC and DynSyn. Duration = time until a fall starts, or the trial's limit."""

from __future__ import annotations

from hbc.model.condition import Condition
from hbc.study import registry
from hbc.study.runner import run_seeds
from hbc.trial.setup import prepare


def evaluate(controller: str, model_name: str, model_path, seeds: list[int], duration: float, values: dict | None,
             out, policy=None, sac_settings=None, log=None) -> list[dict]:
    """Seeded trials of one controller, written as a trial table (no frames)."""
    registry.check_name(controller, "baseline controller")
    setup = prepare(model_name, Condition(controller), values, model_path)
    options = {"policy": policy, "sac_settings": sac_settings} if controller in registry.LEARNED else {}
    return run_seeds(setup, seeds, duration, controller=registry.make(controller, setup, **options),
                     trials_out=out, log=log, progress=log)
