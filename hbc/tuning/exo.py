"""Tuning the exoskeleton's gains by Bayesian optimisation (the paper's Algorithm 2).

Objective of gains x: the negative cumulative balance cost of a trial (the integral of the
cost over time, run to the end even after a fall, so that falling never pays), averaged
over the same seeded trials for every x; or (tuning.objective: standing_time) their mean
standing time. A reference device (the box's zero-torque corner,
say) can be evaluated first, so the history shows what tuning gains over it.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import shutil
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from hbc.core.config import merged
from hbc.core.errors import ConfigError
from hbc.model.condition import Condition
from hbc.model.device import GAINS, Exoskeleton
from hbc.model.push import Push
from hbc.records.tables import atomic_writes
from hbc.study.runner import run_seed
from hbc.trial.setup import TrialSetup, prepare
from hbc.trial.summary import fall_measures
from hbc.tuning import bayesian


@functools.lru_cache(maxsize=2)
def _built(model_name: str, model_path, torque_limit: float, values_json: str) -> TrialSetup:
    """The model with the exoskeleton's actuators: only the torque limit shapes it, so one
    build serves every candidate's gains."""
    values = merged(json.loads(values_json), {"stop_after_fall": -1.0, "planner": {"threads": 1}})
    return prepare(model_name, Condition("exo_tuning", {}, None, Exoskeleton(torque_limit=torque_limit)),
                   values, model_path)


# what a candidate's trials are scored by: "cost", −(mean cumulative balance cost), the
# paper's; or "standing_time", the mean time until a fall starts (the trial's duration if it
# stands), which a single fall moves by less than it moves the cost
OBJECTIVES = ("cost", "standing_time")


def trial_scores(model_name: str, model_path, exo: Exoskeleton, push: Push | None, seed: int,
                 duration: float, values: dict | None) -> dict[str, float]:
    """One tuning trial's score by every objective: its cumulative cost (inf if it diverged)
    and its standing time (0 if it diverged)."""
    base = _built(model_name, model_path, exo.torque_limit, json.dumps(values or {}, sort_keys=True))
    setup = base.with_condition(Condition("exo_tuning", {}, push, exo))
    result = run_seed(setup, seed, duration)
    cost = np.asarray(result.frames.cost, float)
    bad = result.diverged or not np.isfinite(cost).all()
    return {"cost": float("inf") if bad else float(cost.sum() / setup.config.frame_rate),
            "standing_time": 0.0 if bad else float(fall_measures(result, setup.profile)["standing_time"])}



def candidate_objective(scores: np.ndarray, objective: str = "cost") -> float:
    """A candidate's objective (to maximise) from its trials' scores."""
    if objective == "standing_time":
        return float(np.mean(scores))
    finite = scores[np.isfinite(scores)]
    # a diverged trial scores as the worst finite one of the same x, doubled
    worst = 2 * finite.max() if len(finite) else 1e9
    return -float(np.where(np.isfinite(scores), scores, worst).mean())


def tune(model_name: str, model_path, device: Exoskeleton, bounds: dict, push: Push | None, seeds: list[int],
         duration: float, values: dict | None, iterations: int, initial: int, history, seed: int = 0,
         workers: int = 1, log=sys.stderr, reference: dict | None = None, batch: int = 1,
         objective: str = "cost") -> list[dict]:
    """batch: candidates proposed and evaluated together (their trials share the workers);
    objective: one of OBJECTIVES."""
    if objective not in OBJECTIVES:
        raise ConfigError(f"bad exoskeleton tuning objective {objective!r} (known: {', '.join(OBJECTIVES)})")
    unknown = [k for k in bounds if k not in GAINS]
    if unknown:
        raise ConfigError(f"bad exoskeleton bound {unknown[0]!r} (tunable: {', '.join(GAINS)})")
    bounds = {k: (float(lo), float(hi)) for k, (lo, hi) in bounds.items()}

    with ProcessPoolExecutor(max(1, workers)) as pool:
        def evaluate(candidates: list[dict]) -> list[float]:
            """Every candidate's trials in one pool, then each candidate's objective."""
            exos = [dataclasses.replace(device, **gains) for gains in candidates]
            jobs = [(model_name, model_path, exo, push, s, duration, values) for exo in exos for s in seeds]
            scores = np.array([r[objective] for r in pool.map(trial_scores, *zip(*jobs))]).reshape(len(exos), len(seeds))
            return [candidate_objective(row, objective) for row in scores]

        return bayesian.optimise(evaluate, bounds, iterations, initial, history, seed=seed, log=log,
                           given=[reference] if reference else [], batch=batch)


def tune_study(model_name: str, model_path, tuning_json: str, settings_json: str, best_out, history_out,
               workers: int = 1, log=sys.stderr) -> list[dict]:
    """The workflow's tuning (params of hbc/study/plan.py): the best gains as JSON, the history
    as Parquet. The running history is kept beside the output under a name of its settings,
    so an interrupted run resumes where it stopped."""
    t = json.loads(tuning_json)
    key = hashlib.sha256((model_name + tuning_json + settings_json).encode()).hexdigest()[:12]
    running = Path(history_out).with_name(f".bo_history-{key}.parquet")
    rows = tune(model_name, model_path, Exoskeleton.from_spec("exoskeleton.device", t["device"]), t["bounds"],
                Push.from_spec("exoskeleton.tuning.push", t["push"]) if t["push"] else None, t["seeds"],
                t["duration"], json.loads(settings_json), t["iterations"], t["initial"], running, seed=t["seed"],
                workers=workers, log=log, reference=t.get("reference"), batch=t.get("batch", 1),
                objective=t.get("objective", "cost"))
    gains = {**t["device"], **bayesian.best(rows, list(t["bounds"]))}
    atomic_writes([(best_out, lambda tmp: Path(tmp).write_text(json.dumps(gains, indent=2, sort_keys=True))),
                   (history_out, lambda tmp: shutil.copyfile(running, tmp))])
    return rows
