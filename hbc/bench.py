"""Speed and memory, measured side by side in one run on the same states."""

from __future__ import annotations

import os
import resource
import tempfile
import time

import mujoco
import numpy as np

from hbc.core.config import apply_overrides
from hbc.model.build import contact_record, profile_source
from hbc.model.profile import contact_variant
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
        "trial_diverged": result.diverged, "contact": contact_record(model),
    }


def _report(r: dict, label: str) -> None:
    print(f"{label}model {r['model']}: {r['particles']} particles x {r['rollout_steps']} steps of "
          f"{r['rollout_timestep'] * 1000:.1f} ms, {r['threads']} threads on {r['cpus']} CPUs")
    c = r["contact"]
    print(f"contact                  {c['cone']} cone, impratio {c['impratio']:g}, noslip {c['noslip_iterations']}, "
          f"condim {', '.join(map(str, c['condim']))}")
    print(f"raw batched stepping     {r['raw_steps_per_s']:10.0f} steps/s   (the rollout's controls replayed)")
    print(f"rollouts (ctrl + cost)   {r['rollout_steps_per_s']:10.0f} steps/s   ratio {r['rollout_ratio']:.3f}")
    print(f"healthy trial            {r['trial_sim_s']:.2f} sim s in {r['trial_wall_s']:.1f} s wall, "
          f"{r['trial_cpu_s']:.1f} CPU s -> {r['sim_s_per_cpu_core_s']:.4f} sim s per CPU-core-s "
          f"({r['sim_s_per_wall_core_s']:.4f} per wall-core-s)")
    print(f"peak resident memory     {r['peak_rss_mib']:10.0f} MiB")


def _contact_text(contact) -> str:
    return contact if isinstance(contact, str) else " ".join(f"{k}={v}" for k, v in contact.items())


def run_bench(model_name, values=None, model_path=None, profile_path=None, duration=5.0, seed=0, against=None,
              contact=None, against_contact=None):
    """against: KEY=VALUE settings of a second configuration (the old defaults, say), measured
    in the same run, first, and compared. contact: the profile's contact settings changed for
    these settings ({key: value}); against_contact: for the second configuration ({key:
    value}, or "none": the contact as the model file loads)."""
    base = None
    with tempfile.TemporaryDirectory(prefix="hbc-bench-") as folder:  # the profiles are read again when built
        profile = profile_source(model_name, profile_path)
        these = str(contact_variant(profile, contact, folder)) if contact else profile_path
        if against or against_contact:
            other = profile_path
            if against_contact:
                os.mkdir(os.path.join(folder, "against"))
                other = str(contact_variant(profile, None if against_contact == "none" else against_contact,
                                            os.path.join(folder, "against")))
            base = measure(model_name, apply_overrides(values or {}, against or []), model_path, other, duration, seed)
            what = [*(against or []), *([f"contact {_contact_text(against_contact)}"] if against_contact else [])]
            _report(base, f"against ({' '.join(what)}): ")
        r = measure(model_name, values, model_path, these, duration, seed)
        _report(r, "these settings: " if base is not None else "")
    if base is not None:
        print(f"speed-up                 {r['sim_s_per_cpu_core_s'] / base['sim_s_per_cpu_core_s']:.2f}x sim s per "
              f"CPU-core-s, {r['rollout_steps_per_s'] / base['rollout_steps_per_s']:.2f}x rollout steps/s")
        r["against"] = base
    return r
