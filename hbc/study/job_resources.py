"""What a study job asks a cluster for: cores, memory and run time, scaled from measurements.

The reference figures were measured on this project's 2-core machines (docs/experiments/performance-and-scale.md):
CPU seconds per simulated second of one trial at the settings named beside them, the peak
resident memory of a short trial, and the frames a simulated second adds in memory. A job's
CPU time scales with the planner's rollout steps per simulated second, its memory with the
frames it holds before writing its shard. Requests carry a safety factor, because a trial
that falls stops early but one that stands runs to the end, and a busy node runs slower.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hbc.core.config import HbcConfig


@dataclass(frozen=True)
class Reference:
    cpu_s_per_sim_s: float  # one trial on one core, machine otherwise idle
    rollout_steps_per_sim_s: float  # planner work at the settings it was measured with
    base_mem_mb: float  # peak resident memory of a short trial
    frames_mb_per_sim_s: float  # Arrow frames one simulated second adds


def rollout_steps_per_sim_s(config: HbcConfig) -> float:
    p = config.planner
    return p.particles * p.iterations * p.horizon / (p.execution * p.rollout_timestep)


# myofullbody: 439.8 CPU s for two 15 s trials that stood (the default study's HBC baseline,
# one rollout thread; 2 threads in `hbc bench` cost 97.2 CPU s per 5 s); 12 particles,
# 1 iteration, 0.8 s / 0.1 s, 4 ms. ms-human-700: 295-360 s per 5 s trial beside a second
# trial, 24 particles at 2 ms. Memory: 517 and 585 MB after a 0.4 s trial; the default
# study's shard jobs (2 × 5 s) peaked at 592-626 MB; frames 2.98 and 3.79 MB per second.
# The profiles' contact (elliptic cone, impratio 100, condim 4 at the feet) runs at 0.88x
# (MyoFullBody) and 0.79x (MS-Human-700) the speed of the contact the figures above were
# measured on (docs/experiments/feet.md), so their CPU seconds are divided by those ratios.
REFERENCES = {
    "myofullbody": Reference(15.0 / 0.88, 12 * 0.8 / (0.1 * 0.004), 520.0, 3.0),
    "ms-human-700": Reference(72.0 / 0.79, 24 * 0.8 / (0.1 * 0.002), 590.0, 3.8),
}
SAFETY = 1.5
STARTUP_MIN = 5  # model build, imports, writing the shard
PARALLEL_EFFICIENCY = 0.7  # of rollout threads beyond the first


def reference(model_name: str) -> Reference:
    """A shipped model's figures; a model of a user's own gets the slower model's."""
    return REFERENCES.get(model_name, REFERENCES["ms-human-700"])


def cpu_seconds(model_name: str, config: HbcConfig, sim_seconds: float) -> float:
    ref = reference(model_name)
    return ref.cpu_s_per_sim_s * rollout_steps_per_sim_s(config) / ref.rollout_steps_per_sim_s * sim_seconds


def runtime_minutes(model_name: str, config: HbcConfig, sim_seconds: float, cores: int = 1) -> int:
    """Wall minutes for `sim_seconds` of trials spread over `cores` cores."""
    speedup = 1 + PARALLEL_EFFICIENCY * (max(1, cores) - 1)
    return STARTUP_MIN + math.ceil(SAFETY * cpu_seconds(model_name, config, sim_seconds) / speedup / 60)


def memory_mb(model_name: str, held_sim_seconds: float, processes: int = 1) -> int:
    """Resident memory for `processes` trial processes and `held_sim_seconds` of frames held
    until the shard is written (twice: the frames, then the table made of them)."""
    ref = reference(model_name)
    mb = SAFETY * (processes * ref.base_mem_mb + 2 * ref.frames_mb_per_sim_s * held_sim_seconds)
    return int(100 * math.ceil(mb / 100))


# The analysis rules (events, figures, database) read selected columns of the frames through
# DuckDB. On the default study (111 s of frames) they peaked at 97-342 MB and ran 0.5-3 s,
# mostly start-up; its largest query result (the standing frames' muscle columns) held
# 0.11 MB per simulated second and took 0.6 s for 36 s. Memory allows the result and two
# working copies of it.
ANALYSIS_BASE_MEM_MB = 350.0
ANALYSIS_MEM_MB_PER_SIM_S = 0.33
ANALYSIS_CPU_S_PER_SIM_S = 0.03


def analysis_memory_mb(study_sim_seconds: float) -> int:
    mb = SAFETY * (ANALYSIS_BASE_MEM_MB + ANALYSIS_MEM_MB_PER_SIM_S * study_sim_seconds)
    return int(100 * math.ceil(mb / 100))


def analysis_runtime_minutes(study_sim_seconds: float) -> int:
    return 1 + math.ceil(SAFETY * ANALYSIS_CPU_S_PER_SIM_S * study_sim_seconds / 60)


# muscle_means (one shard): the shard's Arrow frames and two float64 (frames, muscles) arrays
def muscle_means_memory_mb(model_name: str, shard_sim_seconds: float) -> int:
    mb = SAFETY * (ANALYSIS_BASE_MEM_MB + 3 * reference(model_name).frames_mb_per_sim_s * shard_sim_seconds)
    return int(100 * math.ceil(mb / 100))


# measured: 809 MB for the default study's three pictures (a model and a GL context each)
def render_memory_mb(model_name: str, study_sim_seconds: float, trial_sim_seconds: float) -> int:
    return analysis_memory_mb(study_sim_seconds) + memory_mb(model_name, trial_sim_seconds)


# measured: 25-50 ms per SAC step on MyoFullBody (416 muscles), training on one core
SAC_S_PER_STEP = 0.05
TORCH_MEM_MB = 1000  # the replay buffer and torch


def sac_runtime_minutes(timesteps: int) -> int:
    return STARTUP_MIN + math.ceil(SAC_S_PER_STEP * timesteps * SAFETY / 60)


def sac_memory_mb(model_name: str) -> int:
    return memory_mb(model_name, 0.0) + TORCH_MEM_MB


PLAIN_S_PER_SIM_S = 2.0  # one plain simulation, no planner: MyoFullBody 0.85 s per s beside another job


def dynsyn_groups_minutes(seconds: float) -> int:
    """DynSyn's random motion, then its clustering (2 s for MyoFullBody's 416 muscles)."""
    return STARTUP_MIN + math.ceil(seconds * PLAIN_S_PER_SIM_S * SAFETY / 60)


BASELINE_MINUTES = STARTUP_MIN + 5  # the baselines other than HBC fall within seconds and plan nothing
