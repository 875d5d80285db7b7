"""The runner of seeds: one controller built for a trial setup, one trial per seed, each
summarised into its row; the rows and (optionally) the frames written together.

Every caller runs trials through here: `hbc simulate`, the study's shards, the baselines,
the exoskeleton's tuning, `hbc bench`, the benchmarks."""

from __future__ import annotations

import time
import uuid
from pathlib import Path

import numpy as np
import pyarrow as pa

from hbc.control.interface import Controller
from hbc.core.errors import HbcError
from hbc.core.limits import check_disk, check_range, frames_megabytes
from hbc.records import tables
from hbc.study import registry
from hbc.trial.loop import Progress, TrialResult, run_trial
from hbc.trial.setup import TrialSetup
from hbc.trial.summary import frame_metadata, summarise


def run_seed(setup: TrialSetup, seed: int, duration: float, controller: Controller | None = None,
             progress=None, stop_requested=None) -> TrialResult:
    """One trial (HBC unless another controller is given), nothing written."""
    return run_trial(setup, controller or registry.make("hbc", setup), seed, duration, progress, stop_requested)


def run_seeds(setup: TrialSetup, seeds, duration: float, *, controller: str | Controller = "hbc",
              trials_out=None, frames_out=None, log=None, progress=None, progress_every: float = 10.0,
              stop_requested=None, metadata: dict | None = None) -> list[dict]:
    """The seeds' trials, one after another, and their rows (tables.TRIAL_SCHEMA).
    trials_out, frames_out: where the rows and the frames go (both written only once every
    trial has run, under temporary names first; both carry one record id).
    log: a stream for a line per trial with the ETA; progress: a stream for the live line
    (simulated time, wall time, ETA) every progress_every seconds. metadata: more hbc metadata
    for both files (a shard's key, hbc/records/manifest.py)."""
    check_duration(duration)
    for seed in seeds:
        check_seed(seed)
    for path in (trials_out, frames_out):
        if path is not None:
            tables.writable(path)
    if frames_out is not None:
        check_disk(Path(frames_out).parent, frames_megabytes(setup.profile.name, duration * len(seeds),
                                                             setup.config.stored_frame_rate), "the trials")
    if isinstance(controller, str):
        controller = registry.make(controller, setup)
    rows, frame_tables, start = [], [], time.perf_counter()
    name = f"{setup.profile.name}/{setup.condition.name}"
    for n, seed in enumerate(seeds, 1):
        if log:
            log.write(f"trial {n}/{len(seeds)}: {name} seed {seed}\n")
        line = Progress(duration, stream=progress, every=progress_every) if progress else None
        result = run_trial(setup, controller, seed, duration, line, stop_requested)
        row = summarise(result, setup, seed, duration)
        rows.append(row)
        if frames_out is not None:
            frame_tables.append(tables.frames_table(row["trial_id"], result.frames, setup.config.stored_every))
        if log:
            wall = time.perf_counter() - start
            log.write(f"trial {n}/{len(seeds)} done: {row['outcome']}, standing {row['standing_time']:.2f} s; "
                      f"{wall:.0f} s wall, ETA {wall / n * (len(seeds) - n):.0f} s\n")
            log.flush()
    meta = {**frame_metadata(setup.model, setup.profile), **(metadata or {}), "record_id": uuid.uuid4().hex}
    writes = []
    if frames_out is not None:
        frames = pa.concat_tables(frame_tables) if frame_tables else tables.FRAME_SCHEMA.empty_table()
        writes.append((frames_out, tables.parquet_writer(tables.with_metadata(frames, meta))))
    if trials_out is not None:
        writes.append((trials_out, tables.parquet_writer(tables.with_metadata(tables.trial_table(rows), meta))))
    tables.atomic_writes(writes)
    return rows


SEED_MAX = 2**63 - 1  # seeds are stored as int64


def check_duration(duration: float) -> None:
    check_range("--duration", duration, "duration", error=HbcError)


def check_seed(seed: int) -> None:
    if isinstance(seed, bool) or not (isinstance(seed, (int, np.integer)) and 0 <= seed <= SEED_MAX):
        raise HbcError(f"bad value --seed {seed}: must be an integer in [0, 2**63 - 1]")
