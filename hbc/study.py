"""A study: each condition fans out into shards of seeded trials.

A trial's seed comes from the base seed, the condition's seed key (its name unless the
config says otherwise) and the trial's index, never from the shard layout, so adding
trials adds shards and leaves the old ones as they were.
"""

from __future__ import annotations

import hashlib
import sys
import time
from pathlib import Path

import pyarrow as pa

from . import records
from .config import effective_config
from .errors import ConfigError
from .exo import Exoskeleton
from .model import Condition, build
from .push import Push
from .simulate import frame_metadata, summarise
from .trial import Progress, run_trial


def trial_seed(base_seed: int, seed_key: str, index: int) -> int:
    digest = hashlib.sha256(f"{base_seed}/{seed_key}/{index}".encode()).digest()
    return int.from_bytes(digest[:4], "little") & 0x7FFFFFFF


def shard_count(trials: int, per_shard: int) -> int:
    return -(-trials // per_shard)


def shard_indices(trials: int, per_shard: int, shard: int) -> list[int]:
    return list(range(shard * per_shard, min(trials, (shard + 1) * per_shard)))


def condition_from_spec(name: str, spec: dict | None) -> Condition:
    """A condition of the study config: muscle_force_scale {muscle or group.side: factor},
    push {times, force, duration, body} and exo {torque_limit, gains, ...}."""
    spec = spec or {}
    scale = spec.get("muscle_force_scale") or {}
    if not isinstance(scale, dict):
        raise ConfigError(f"bad config value conditions.{name}.muscle_force_scale: expected a mapping")
    push = Push.from_spec(f"conditions.{name}.push", spec["push"]) if spec.get("push") else None
    exo = Exoskeleton.from_spec(f"conditions.{name}.exo", spec["exo"]) if spec.get("exo") is not None else None
    return Condition(name, {str(k): v for k, v in scale.items()}, push, exo)


def run_shard(model_name: str, condition: Condition, seeds: list[int], duration: float,
              values: dict | None, trials_out: str | Path, frames_out: str | Path,
              model_path=None, profile_path=None, log=sys.stderr) -> list[dict]:
    """Run the shard's trials one after another and write its two files (frames first)."""
    model, profile, applied = build(model_name, model_path, condition, profile_path)
    config = effective_config(profile.raw.get("settings"), values)
    rows, frame_tables, start = [], [], time.perf_counter()
    for n, seed in enumerate(seeds, 1):
        log.write(f"trial {n}/{len(seeds)}: {profile.name}/{condition.name} seed {seed}\n")
        result = run_trial(model, profile, config, seed, duration, Progress(duration, stream=log, every=10.0),
                           push=condition.push, exo=condition.exo)
        row = summarise(result, profile, condition, applied, seed, duration, config)
        rows.append(row)
        frame_tables.append(records.frames_table(row["trial_id"], result.frames))
        wall = time.perf_counter() - start
        log.write(f"trial {n}/{len(seeds)} done: {row['outcome']}, standing {row['standing_time']:.2f} s; "
                  f"shard {wall:.0f} s wall, ETA {wall / n * (len(seeds) - n):.0f} s\n")
        log.flush()
    meta = frame_metadata(model, profile)
    frames = pa.concat_tables(frame_tables) if frame_tables else records.FRAME_SCHEMA.empty_table()
    records.write_atomic(records.with_metadata(frames, meta), frames_out)
    records.write_atomic(records.with_metadata(records.trial_table(rows), meta), trials_out)
    return rows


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
