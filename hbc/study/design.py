"""A study: each condition fans out into shards of seeded trials.

A trial's seed comes from the base seed, the condition's seed key (its name unless the
config says otherwise) and the trial's index, never from the shard layout, so adding
trials adds shards and leaves the old ones as they were.
"""

from __future__ import annotations

import hashlib
import math
import re
import sys

import mujoco

from hbc.core.config import HbcConfig, effective_config, merged, read_yaml
from hbc.core.errors import ConfigError
from hbc.core.limits import check_disk, check_range, frames_megabytes
from hbc.model.build import contact_options, load_model, model_xml_path
from hbc.model.condition import Condition
from hbc.model.device import Exoskeleton
from hbc.model.profile import load_profile_file
from hbc.model.push import Push
from hbc.study.registry import check_name
from hbc.study.runner import run_seeds
from hbc.trial.setup import check_step_multiples, prepare


def trial_seed(base_seed: int, seed_key: str, index: int) -> int:
    digest = hashlib.sha256(f"{base_seed}/{seed_key}/{index}".encode()).digest()
    return int.from_bytes(digest[:4], "little") & 0x7FFFFFFF


def shard_count(trials: int, per_shard: int) -> int:
    return -(-trials // per_shard)


def shard_indices(trials: int, per_shard: int, shard: int) -> list[int]:
    return list(range(shard * per_shard, min(trials, (shard + 1) * per_shard)))


def condition_settings(study: dict, name: str | None) -> dict:
    """A condition's settings: the study's, then the condition's own over them (the model
    profile's go under both, in hbc.core.config.effective_config; the job's threads over all)."""
    own = study["conditions"][name].get("settings") if name else None
    return merged(study.get("settings"), own)


def study_condition(study: dict, name: str) -> Condition:
    """A condition of a study config, parsed; an `optimised` exoskeleton with the device's
    settings (its tuned gains come only when its shards run)."""
    exo = study.get("exoskeleton")
    return Condition.from_spec(name, study["conditions"][name], exo.get("device", {}) if exo else None)


def condition_duration(study: dict, name: str) -> float:
    """Simulated seconds of a condition's trials: its own `duration`, else the study's."""
    return float(study["conditions"][name].get("duration", study["duration"]))


def run_shard(model_name: str, condition_name: str, changes: dict, seeds: list[int], duration: float,
              values: dict | None, trials_out, frames_out, model_path=None, profile_path=None,
              tuned_gains: dict | None = None, log=sys.stderr, metadata: dict | None = None) -> list[dict]:
    """A shard's trials of one condition, written as its trials and frames files (with
    `metadata`, its key). changes: the condition's spec in the study config; an `optimised`
    exoskeleton takes tuned_gains."""
    setup = prepare(model_name, Condition.from_spec(condition_name, changes, tuned_gains), values, model_path,
                    profile_path)
    return run_seeds(setup, seeds, duration, trials_out=trials_out, frames_out=frames_out, log=log, progress=log,
                     metadata=metadata)


def seeds_for(base_seed: int, seed_key: str, indices: list[int]) -> list[int]:
    seeds = [trial_seed(base_seed, seed_key, i) for i in indices]
    if len(set(seeds)) != len(seeds):  # 31-bit hashes: vanishingly rare, but never silently
        raise ConfigError(f"seed collision in {seed_key}: pick another base_seed")
    return seeds


def shard_plan(study: dict) -> list[dict]:
    """Every shard of a study config: condition, shard number, trial indices and seeds."""
    plan = []
    per = int(study["trials_per_shard"])
    for name, spec in study["conditions"].items():
        trials = int(spec.get("trials", 0))
        key = spec.get("seed_key", name)
        for k in range(shard_count(trials, per)):
            idx = shard_indices(trials, per, k)
            plan.append({"condition": name, "shard": k, "indices": idx,
                         "seeds": seeds_for(int(study["base_seed"]), key, idx)})
    return plan


def reference_condition(study: dict) -> str:
    """The condition others are drawn against: analysis.reference_condition, else healthy, else the first."""
    names = list(study["conditions"])
    return (study.get("analysis") or {}).get("reference_condition") or ("healthy" if "healthy" in names else names[0])


def quiet_conditions(study: dict) -> list[str]:
    """The conditions of the quiet-standing statistics: analysis.quiet_conditions, else those without pushes."""
    given = (study.get("analysis") or {}).get("quiet_conditions")
    return sorted(given or [c for c, spec in study["conditions"].items() if not spec.get("push")])


def check_study(study: dict, config_files=()) -> dict:
    """Everything about a study config that would fail only once its jobs run, checked before
    any job starts (ConfigError, one line), one section at a time. Returns the model's raw
    profile."""
    for path in config_files:  # Snakemake's own YAML reader lets a repeated key win silently
        read_yaml(path, "study config")
    _check_condition_names(study["conditions"])
    _check_numbers(study)
    _check_analysis(study)
    raw = load_profile_file(study["model"])
    exo = study.get("exoskeleton")
    if exo:  # named as the config writes it, before the conditions that take it
        Exoskeleton.from_spec("exoskeleton.device", exo.get("device") or {})
    muscle_names, body_names = _check_conditions(study, raw)
    if exo:
        _check_exoskeleton(exo, study["conditions"])
    for name in (study.get("baselines") or {}).get("controllers", []):
        check_name(name, "controller in baselines.controllers")
    _check_model_names(study, raw, muscle_names, body_names)
    return raw


def _check_condition_names(conditions: dict) -> None:
    for name in conditions:  # YAML reads `1:` and `true:` as a number and a boolean
        if not (isinstance(name, str) and CONDITION_NAME.fullmatch(name)):
            typed = str(name).lower() if isinstance(name, bool) else name
            raise ConfigError(f"bad condition name {name!r}: must be text of letters, digits, _ and - "
                              f"(quote it in YAML: '{typed}':)")


def _check_analysis(study: dict) -> None:
    conditions = study["conditions"]
    if reference_condition(study) not in conditions:
        raise ConfigError(f"analysis.reference_condition: no condition named {reference_condition(study)!r}")
    for c in quiet_conditions(study):
        if c not in conditions:
            raise ConfigError(f"analysis.quiet_conditions: no condition named {c!r}")


def _check_conditions(study: dict, raw: dict) -> tuple[set, set]:
    """Each condition's settings, muscles and pushes; returns the (condition, muscle) and
    (condition, body) names that only the model can confirm."""
    xml = model_xml_path(raw, study.get("model_path"))
    contact_options(raw)
    timestep = mujoco.MjSpec.from_file(str(xml)).option.timestep  # parsed, not compiled
    muscle_names, body_names = set(), set()
    for name in study["conditions"]:
        check_step_multiples(effective_config(raw.get("settings"), condition_settings(study, name)), timestep)
        condition = study_condition(study, name)
        muscle_names |= {(name, key) for key in condition.muscle_names(raw["muscles"])}
        if condition.push:
            duration = condition_duration(study, name)
            late = [t for t in condition.push.times if t >= duration]
            if late:
                raise ConfigError(f"conditions.{name}.push: a push at {late[0]} s, at or after the trial's end "
                                  f"(duration {duration} s)")
            if condition.push.body == "head" and raw["bodies"].get("head") is None:
                raise ConfigError(f"conditions.{name}.push.body: the profile has no head (push another body by its name)")
            if condition.push.body not in ("pelvis", "head"):
                body_names.add((name, condition.push.body))
    return muscle_names, body_names


def _check_model_names(study: dict, raw: dict, muscle_names: set, body_names: set) -> None:
    """Muscles and bodies the conditions name, against the model (loaded only if needed)."""
    if not (muscle_names or body_names):
        return
    model = load_model(study["model"], study.get("model_path"))
    actuators = {model.actuator(i).name for i in range(model.nu)}
    bodies = {model.body(i).name for i in range(model.nbody)}
    for name, key in sorted(muscle_names):
        if key not in actuators:
            hint = f" (a muscle group needs its side: {key}.left or {key}.right)" if key in raw["muscles"] else ""
            raise ConfigError(f"conditions.{name}.muscle_force_scale: the model has no muscle {key!r}{hint}")
    for name, body in sorted(body_names):
        if body not in bodies:
            raise ConfigError(f"conditions.{name}.push.body: the model has no body {body!r} (or use pelvis, head)")


CONDITION_NAME = re.compile(r"[A-Za-z0-9_-]+")


def _check_numbers(study: dict) -> None:
    """Every number of a study config in its range (hbc/core/limits.py), and room on the disk for
    the frames it would write."""
    bad = "bad config value"
    conditions = study["conditions"]
    baselines = study.get("baselines") or {}
    durations = [("duration", study["duration"])]
    durations += [(f"conditions.{name}.duration", spec["duration"]) for name, spec in conditions.items()
                  if spec.get("duration") is not None]
    if baselines:
        durations.append(("baselines.duration", baselines.get("duration", 1.0)))
        check_range("baselines.trials", baselines.get("trials", 1), "some_trials", label=bad)
    for key, duration in durations:
        check_range(key, duration, "duration", label=bad)
    check_range("trials_per_shard", study["trials_per_shard"], "trials_per_shard", label=bad)
    check_range("threads_per_trial", study.get("threads_per_trial", 1), "threads_per_trial", label=bad)
    if isinstance(study["base_seed"], bool) or not isinstance(study["base_seed"], int) \
            or not 0 <= study["base_seed"] < 2**63:
        raise ConfigError(f"{bad} base_seed={study['base_seed']!r}: must be an integer in [0, 2**63 - 1]")
    for name, spec in conditions.items():
        check_range(f"conditions.{name}.trials", spec.get("trials", 0), "trials", label=bad)
    analysis = study.get("analysis") or {}
    for key, kind in (("settle_time", "time"), ("balance_region_mass", "positive_share"),
                      ("balance_region_bin", "positive_share"), ("com_examples", "examples")):
        if key in analysis:
            check_range(f"analysis.{key}", analysis[key], kind, label=bad)
    tuning = (study.get("exoskeleton") or {}).get("tuning")
    if tuning:
        check_range("exoskeleton.tuning.duration", tuning["duration"], "evaluation_duration", label=bad)
        check_range("exoskeleton.tuning.trials", tuning["trials"], "some_trials", label=bad)
        check_range("exoskeleton.tuning.seed", tuning.get("seed", 0), "seed", label=bad)
        for key in ("iterations", "initial", "batch"):
            if key in tuning:
                check_range(f"exoskeleton.tuning.{key}", tuning[key], "iterations_bo", label=bad)
        check_range("exoskeleton.tuning.workers", tuning.get("workers", 1), "workers", label=bad)
    curve = study.get("push_curve")
    if curve:
        check_range("push_curve.time", curve.get("time", 1.0), "time", label=bad)
        check_range("push_curve.trials", curve["trials"], "some_trials", label=bad)
        for k, level in enumerate(curve["levels"]):
            check_range(f"push_curve.levels[{k}].force", level["force"], "curve_push_force", label=bad)
            check_range(f"push_curve.levels[{k}].duration", level["duration"], "push_duration", label=bad)
    sim_seconds = sum(condition_duration(study, name) * int(spec.get("trials", 0)) for name, spec in conditions.items())
    check_disk("results", frames_megabytes(study["model"], sim_seconds, _stored_frame_rate(study)), "the study")


def _stored_frame_rate(study: dict) -> float:
    """The frames' stored rate of a study: the most any condition stores (500 Hz by default)."""
    rates = [((study.get("settings") or {}) | (spec.get("settings") or {})).get("stored_frame_rate")
             for spec in study["conditions"].values()]
    rates = [r for r in rates if isinstance(r, (int, float)) and math.isfinite(r) and r > 0]
    return max(rates, default=HbcConfig().stored_frame_rate)


def _check_exoskeleton(exo: dict, conditions: dict) -> None:
    for role in ("without", "with"):
        name = exo["push_test"][role]
        if name not in conditions:
            raise ConfigError(f"exoskeleton.push_test.{role}: no condition named {name!r}")
    for gain, (lo, hi) in exo["bounds"].items():
        if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
            raise ConfigError(f"exoskeleton.bounds.{gain}: [{lo}, {hi}] is not an interval (low <= high)")
    t = exo["tuning"]
    if t["initial"] > t["iterations"]:
        raise ConfigError(f"exoskeleton.tuning: initial={t['initial']} is more than iterations={t['iterations']}")
    if t.get("push"):
        push = Push.from_spec("exoskeleton.tuning.push", t["push"])
        if max(push.times) >= t["duration"]:
            raise ConfigError(f"exoskeleton.tuning.push: a push at {max(push.times)} s, at or after the tuning "
                              f"trials' end (duration {t['duration']} s)")
    reference = t.get("reference")
    if reference and set(reference) != set(exo["bounds"]):
        raise ConfigError(f"exoskeleton.tuning.reference must give exactly the bounds' gains: {', '.join(exo['bounds'])}")
    if reference and any(not lo <= reference[g] <= hi for g, (lo, hi) in exo["bounds"].items()):
        raise ConfigError("exoskeleton.tuning.reference: outside the optimisation bounds")
