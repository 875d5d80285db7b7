"""DynSyn (He et al. 2024, "Dynamical Synergistic Representation for Efficient Learning and
Control in Overactuated Embodied Systems"), the paper's leading deep-RL baseline, on
stable-baselines3's SAC.

1. The representation, from the dynamics alone: the body, its root held in the air and
   contacts off, is moved by random joint velocities (redrawn every `period` seconds) with
   every muscle off, and each muscle's length is recorded. Two muscles are similar when their
   min-max normalised lengths point the same way (the cosine similarity of windows of 100
   frames, averaged); k-medoids (FasterPAM) on 1 − similarity splits the muscles into
   `groups` groups.
2. The policy: SAC's actor puts out one control per group; each group's other muscles get that
   control times a state-dependent weight 1 + w(s), |w| <= a weight amplitude that stays 0 for
   the first `weight_start` share of the training budget and then grows linearly to
   `weight_amp` at its end (DynSyn's schedule). The critic sees every muscle's control.

The environment, reward and evaluation are SAC's (hbc/baselines/sac.py): only the representation differs.
This module builds the representation; hbc/baselines/dynsyn_policy.py is the policy (torch).
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from hbc.core.errors import ConfigError
from hbc.core.limits import check_range
from hbc.model.mujoco_tools import joint_widths, muscle_actuators
from hbc.model.profile import root_joints
from hbc.model.start import seeded_start
from hbc.records.tables import atomic_write

SIMILARITY_WINDOW = 100  # frames per window of the cosine similarity (DynSyn's)
RESTARTS = 20  # k-medoids restarts; the lowest loss is kept


# upper bounds (hbc/core/limits.py) of the settings with one
DYNSYN_RANGES = {"groups": "trials", "seconds": "duration", "velocity": "weight", "period": "horizon", "seed": "seed"}


@dataclass(frozen=True)
class DynSynSettings:
    # muscle groups; 0: DynSyn's full-body ratio, 200 groups for 700 muscles
    groups: int = 0
    seconds: float = 20.0  # of random motion for the similarity
    velocity: float = 5.0  # rad/s: joint velocities drawn uniformly in ±velocity (DynSyn's full body: 5)
    period: float = 0.01  # s between draws
    weight_amp: float = 0.1  # the largest |w|
    weight_start: float = 0.6  # share of the budget before the weights act (DynSyn's full body: 3e7 of 5e7)
    weight_log_std: float = 0.5  # the weights' exploration noise (DynSyn's)
    seed: int = 0

    @classmethod
    def from_spec(cls, spec: dict | None) -> "DynSynSettings":
        spec = dict(spec or {})
        known = {f.name for f in dataclasses.fields(cls)}
        ints = {"groups", "seed"}
        for k, v in spec.items():
            if k not in known:
                raise ConfigError(f"unknown config key baselines.dynsyn.{k} (known: {', '.join(sorted(known))})")
            number = not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)
            if k in ints:
                ok, want = number and v >= 0 and v == int(v), "a whole number >= 0"
            elif k == "weight_start":
                ok, want = number and 0 <= v < 1, "a share in [0, 1)"
            elif k == "weight_amp":
                ok, want = number and v >= 0, "a non-negative number"
            elif k == "weight_log_std":
                ok, want = number, "a finite number"
            else:
                ok, want = number and v > 0, "a positive number"
            if not ok:
                raise ConfigError(f"bad config value baselines.dynsyn.{k}={v!r}: expected {want}")
            if k in DYNSYN_RANGES:
                check_range(f"baselines.dynsyn.{k}", v, DYNSYN_RANGES[k], label="bad config value")
        return cls(**{k: int(v) if k in ints else float(v) for k, v in spec.items()})

    def group_count(self, muscles: int) -> int:
        n = self.groups or max(1, round(muscles * 200 / 700))
        if n > muscles:
            raise ConfigError(f"bad config value baselines.dynsyn.groups={n}: the model has {muscles} muscles")
        return n


def joint_addresses(model: mujoco.MjModel, joints) -> tuple[np.ndarray, np.ndarray]:
    """(qpos addresses, dof addresses) of joints."""
    widths = [joint_widths(model.jnt_type[j]) for j in joints]
    qpos = [model.jnt_qposadr[j] + k for j, (nq, _) in zip(joints, widths) for k in range(nq)]
    dofs = [model.jnt_dofadr[j] + k for j, (_, nv) in zip(joints, widths) for k in range(nv)]
    return np.array(qpos, int), np.array(dofs, int)


def random_motion_lengths(setup, settings: DynSynSettings, log=None) -> np.ndarray:
    """(frames, muscles) muscle lengths under random joint velocities, every muscle off, the
    root held where it starts and contacts off (DynSyn's generation, its body held in the air)."""
    model, profile = setup.model, setup.profile
    rng = np.random.default_rng(settings.seed)
    data = seeded_start(model, profile, rng, setup.kinematics)
    muscles = muscle_actuators(model)
    root_q, root_v = joint_addresses(model, root_joints(model))
    held = data.qpos[root_q].copy()
    steps = max(1, int(round(settings.seconds / model.opt.timestep)))
    period = max(1, int(round(settings.period / model.opt.timestep)))
    frames = -(-steps // SIMILARITY_WINDOW) * SIMILARITY_WINDOW  # whole windows
    lengths = np.empty((frames, len(muscles)))
    saved_flags = model.opt.disableflags
    model.opt.disableflags = saved_flags | mujoco.mjtDisableBit.mjDSBL_CONTACT
    try:
        data.ctrl[:] = 0.0
        for k in range(frames):
            if k % period == 0:
                data.qvel[:] = rng.uniform(-settings.velocity, settings.velocity, model.nv)
            data.qvel[root_v] = 0.0
            mujoco.mj_step(model, data)
            data.qpos[root_q] = held
            if not np.isfinite(data.qpos).all():
                raise FloatingPointError(f"the random motion diverged at frame {k}")
            lengths[k] = data.actuator_length[muscles]
            if log is not None and k % 5000 == 0:
                log.write(f"dynsyn random motion: frame {k}/{frames}\n")
    finally:
        model.opt.disableflags = saved_flags
    return lengths


def length_similarity(lengths: np.ndarray) -> np.ndarray:
    """(muscles, muscles) cosine similarity of the min-max normalised lengths, averaged over
    windows of SIMILARITY_WINDOW frames."""
    lo, hi = lengths.min(axis=0), lengths.max(axis=0)
    x = (lengths - lo) / np.where(hi > lo, hi - lo, 1.0)
    x = x.reshape(-1, SIMILARITY_WINDOW, x.shape[1])
    norm = np.linalg.norm(x, axis=1)  # (windows, muscles)
    dots = np.einsum("wfi,wfj->wij", x, x)
    return (dots / (norm[:, :, None] * norm[:, None, :] + np.finfo(float).eps)).mean(axis=0)


def muscle_groups(similarity: np.ndarray, n: int, seed: int = 0) -> tuple[list[list[int]], float]:
    """k-medoids groups of muscle positions (each sorted, groups ordered by their first muscle)
    and the clustering's loss, the best of RESTARTS seeded FasterPAM runs."""
    import kmedoids

    dissimilarity = np.clip(1.0 - similarity, 0.0, None)
    np.fill_diagonal(dissimilarity, 0.0)
    best = min((kmedoids.fasterpam(dissimilarity, n, max_iter=10000, random_state=seed + r, n_cpu=1)
                for r in range(RESTARTS)), key=lambda c: c.loss)
    groups = sorted(np.flatnonzero(best.labels == g).tolist() for g in range(n))
    return [g for g in groups if g], float(best.loss)


def build_groups(setup, settings: DynSynSettings, out, log=None) -> dict:
    """The representation of setup's model, written as JSON: groups of muscle positions (in
    the order of the muscle actuators) and their names."""
    model = setup.model
    muscles = muscle_actuators(model)
    n = settings.group_count(len(muscles))
    lengths = random_motion_lengths(setup, settings, log)
    groups, loss = muscle_groups(length_similarity(lengths), n, settings.seed)
    names = [model.actuator(int(a)).name for a in muscles]
    record = {"groups": groups, "names": [[names[i] for i in g] for g in groups], "muscles": len(muscles),
              "frames": len(lengths), "loss": loss, "settings": dataclasses.asdict(settings)}
    atomic_write(out, lambda tmp: Path(tmp).write_text(json.dumps(record, indent=1)))
    return record


def read_groups(path, model: mujoco.MjModel) -> list[list[int]]:
    """The groups of a file build_groups wrote, checked against model's muscles."""
    muscles = len(muscle_actuators(model))
    groups = json.loads(Path(path).read_text())["groups"]
    if sorted(i for g in groups for i in g) != list(range(muscles)):
        raise ConfigError(f"{path}: its groups do not cover the model's {muscles} muscles once each")
    return groups
