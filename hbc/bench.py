"""Speed and memory, measured side by side in one run on the same states."""

from __future__ import annotations

import os
import resource
import time

import mujoco
import numpy as np

from hbc.core.config import apply_overrides
from hbc.model.start import seeded_start
from hbc.study import registry
from hbc.study.runner import run_seed
from hbc.trial.setup import prepare


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def measure(model_name: str, values: dict | None = None, model_path=None, profile_path=None,
            duration: float = 5.0, seed: int = 0, repeats: int = 3) -> dict:
    setup = prepare(model_name, None, values, model_path, profile_path)
    model, profile, kin = setup.model, setup.profile, setup.kinematics
    data = seeded_start(model, profile, np.random.default_rng(seed), kin)
    hbc = registry.make("hbc", setup)
    ro, rm = hbc.rollouts, hbc.rollout_model
    state = np.empty(mujoco.mj_stateSize(rm.model, mujoco.mjtState.mjSTATE_INTEGRATION))
    rm.state(model, data, state)
    z = np.repeat(profile.q_ref[profile.planned_qpos][None], ro.batch.nsim, axis=0)
    target = hbc.lengths_at(z)[:, rm.muscles]
    n, steps = ro.batch.nsim, ro.steps
    controls: list = []
    ro.costs(state, target, applied_controls=controls)  # the controls the reference replays: the same physics
    raw, full = [], []
    for _ in range(repeats):  # interleaved, so drift hits both alike
        t = time.perf_counter(); ro.replay(state, controls); raw.append(time.perf_counter() - t)
        t = time.perf_counter(); ro.costs(state, target); full.append(time.perf_counter() - t)
    raw_rate = n * steps / min(raw)
    full_rate = n * steps / min(full)
    cpu0, wall0 = _cpu(), time.perf_counter()
    result = run_seed(setup, seed, duration, hbc)
    cpu, wall = _cpu() - cpu0, time.perf_counter() - wall0
    sim = result.steps * model.opt.timestep
    threads = ro.batch.nthread
    return {
        "model": profile.name, "particles": n, "rollout_steps": steps,
        "rollout_timestep": ro.model.opt.timestep, "threads": threads, "cpus": os.cpu_count(),
        "raw_steps_per_s": raw_rate, "rollout_steps_per_s": full_rate, "rollout_ratio": full_rate / raw_rate,
        "trial_sim_s": sim, "trial_wall_s": wall, "trial_cpu_s": cpu,
        "sim_s_per_cpu_core_s": sim / cpu, "sim_s_per_wall_core_s": sim / (wall * threads),
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "trial_diverged": result.diverged,
    }


def _report(r: dict, label: str) -> None:
    print(f"{label}model {r['model']}: {r['particles']} particles x {r['rollout_steps']} steps of "
          f"{r['rollout_timestep'] * 1000:.1f} ms, {r['threads']} threads on {r['cpus']} CPUs")
    print(f"raw batched stepping     {r['raw_steps_per_s']:10.0f} steps/s   (the rollout's controls replayed)")
    print(f"rollouts (ctrl + cost)   {r['rollout_steps_per_s']:10.0f} steps/s   ratio {r['rollout_ratio']:.3f}")
    print(f"healthy trial            {r['trial_sim_s']:.2f} sim s in {r['trial_wall_s']:.1f} s wall, "
          f"{r['trial_cpu_s']:.1f} CPU s -> {r['sim_s_per_cpu_core_s']:.4f} sim s per CPU-core-s "
          f"({r['sim_s_per_wall_core_s']:.4f} per wall-core-s)")
    print(f"peak resident memory     {r['peak_rss_mib']:10.0f} MiB")


def run_bench(model_name, values=None, model_path=None, profile_path=None, duration=5.0, seed=0, against=None):
    """against: KEY=VALUE settings of a second configuration (the old defaults, say), measured
    in the same run, first, and compared."""
    base = None
    if against:
        base = measure(model_name, apply_overrides(values or {}, against), model_path, profile_path, duration, seed)
        _report(base, f"against ({' '.join(against)}): ")
    r = measure(model_name, values, model_path, profile_path, duration, seed)
    _report(r, "these settings: " if against else "")
    if base is not None:
        print(f"speed-up                 {r['sim_s_per_cpu_core_s'] / base['sim_s_per_cpu_core_s']:.2f}x sim s per "
              f"CPU-core-s, {r['rollout_steps_per_s'] / base['rollout_steps_per_s']:.2f}x rollout steps/s")
        r["against"] = base
    return r
