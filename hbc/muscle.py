"""MuJoCo's muscle model, vectorised over muscles (and any leading batch axes).

Mirrors mju_muscleGain, mju_muscleBias and mju_muscleDynamics: force is
gain(l, v)·act + bias(l), both negative (pulling), each with its own parameter
row (actuator_gainprm, actuator_biasprm).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

MINVAL = mujoco.mjMINVAL


@dataclass(frozen=True)
class MuscleParams:
    """Per-muscle constants read from a compiled model."""

    ids: np.ndarray  # actuator ids of the muscles
    names: tuple[str, ...]
    gainprm: np.ndarray  # (nmus, 9)
    biasprm: np.ndarray  # (nmus, 9)
    dynprm: np.ndarray  # (nmus, 3)
    lengthrange: np.ndarray  # (nmus, 2)
    acc0: np.ndarray  # (nmus,)
    ctrlrange: np.ndarray  # (nmus, 2)

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> "MuscleParams":
        ids = np.flatnonzero(
            (model.actuator_gaintype == mujoco.mjtGain.mjGAIN_MUSCLE)
            & (model.actuator_dyntype == mujoco.mjtDyn.mjDYN_MUSCLE)
        )
        lo = np.where(model.actuator_ctrllimited[ids], model.actuator_ctrlrange[ids, 0], 0.0)
        hi = np.where(model.actuator_ctrllimited[ids], model.actuator_ctrlrange[ids, 1], 1.0)
        return cls(
            ids=ids,
            names=tuple(model.actuator(int(i)).name for i in ids),
            gainprm=model.actuator_gainprm[ids, :9].copy(),
            biasprm=model.actuator_biasprm[ids, :9].copy(),
            dynprm=model.actuator_dynprm[ids, :3].copy(),
            lengthrange=model.actuator_lengthrange[ids].copy(),
            acc0=model.actuator_acc0[ids].copy(),
            ctrlrange=np.stack([np.maximum(lo, 0.0), np.minimum(hi, 1.0)], axis=1),
        )

    @property
    def size(self) -> int:
        return len(self.ids)

    @property
    def length_span(self) -> np.ndarray:
        """l_range of the paper: actuator length range, used to normalise lengths."""
        return np.maximum(self.lengthrange[:, 1] - self.lengthrange[:, 0], MINVAL)

    def peak_force(self, prm: np.ndarray | None = None) -> np.ndarray:
        prm = self.gainprm if prm is None else prm
        force = prm[:, 2]
        return np.where(force < 0, prm[:, 3] / np.maximum(MINVAL, self.acc0), force)


def _normalised_length(params: MuscleParams, prm: np.ndarray, length: np.ndarray):
    lo, hi = prm[:, 0], prm[:, 1]
    lr = params.lengthrange
    l0 = (lr[:, 1] - lr[:, 0]) / np.maximum(MINVAL, hi - lo)
    return lo + (length - lr[:, 0]) / np.maximum(MINVAL, l0), l0


def force_length(L: np.ndarray, lmin: np.ndarray, lmax: np.ndarray) -> np.ndarray:
    a = 0.5 * (lmin + 1)
    b = 0.5 * (1 + lmax)
    x1 = (L - lmin) / np.maximum(MINVAL, a - lmin)
    x2 = (1 - L) / np.maximum(MINVAL, 1 - a)
    x3 = (L - 1) / np.maximum(MINVAL, b - 1)
    x4 = (lmax - L) / np.maximum(MINVAL, lmax - b)
    out = np.where(
        L <= a, 0.5 * x1 * x1,
        np.where(L <= 1, 1 - 0.5 * x2 * x2, np.where(L <= b, 1 - 0.5 * x3 * x3, 0.5 * x4 * x4)),
    )
    return np.where((L < lmin) | (L > lmax), 0.0, out)


def force_velocity(V: np.ndarray, fvmax: np.ndarray) -> np.ndarray:
    y = fvmax - 1
    return np.where(
        V <= -1, 0.0,
        np.where(
            V <= 0, (V + 1) ** 2,
            np.where(V <= y, fvmax - (y - V) ** 2 / np.maximum(MINVAL, y), fvmax),
        ),
    )


def gain(params: MuscleParams, length: np.ndarray, velocity: np.ndarray) -> np.ndarray:
    """Active force per unit activation (negative), like mju_muscleGain."""
    prm = params.gainprm
    L, l0 = _normalised_length(params, prm, length)
    V = velocity / np.maximum(MINVAL, l0 * prm[:, 6])
    fl = force_length(L, prm[:, 4], prm[:, 5])
    fv = force_velocity(V, prm[:, 8])
    return -params.peak_force(prm) * fl * fv


def bias(params: MuscleParams, length: np.ndarray) -> np.ndarray:
    """Passive force (negative), like mju_muscleBias, from biasprm."""
    prm = params.biasprm
    L, _ = _normalised_length(params, prm, length)
    b = 0.5 * (1 + prm[:, 5])
    scale = -params.peak_force(prm) * prm[:, 7]
    x_low = (L - 1) / np.maximum(MINVAL, b - 1)
    x_high = (L - b) / np.maximum(MINVAL, b - 1)
    return np.where(L <= 1, 0.0, np.where(L <= b, scale * 0.5 * x_low**2, scale * (0.5 + x_high)))


def _sigmoid(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (3 * x * (2 * x - 5) + 10)


def time_constants(params: MuscleParams, act: np.ndarray):
    a = np.clip(act, 0.0, 1.0)
    tau_act = params.dynprm[:, 0] * (0.5 + 1.5 * a)
    tau_deact = params.dynprm[:, 1] / (0.5 + 1.5 * a)
    return tau_act, tau_deact


def dynamics(params: MuscleParams, ctrl: np.ndarray, act: np.ndarray) -> np.ndarray:
    """d act / dt, like mju_muscleDynamics."""
    tau_act, tau_deact = time_constants(params, act)
    dctrl = np.clip(ctrl, 0.0, 1.0) - act
    width = params.dynprm[:, 2]
    smooth = width >= MINVAL
    tau_hard = np.where(dctrl > 0, tau_act, tau_deact)
    tau_soft = tau_deact + (tau_act - tau_deact) * _sigmoid(dctrl / np.where(smooth, width, 1.0) + 0.5)
    tau = np.where(smooth, tau_soft, tau_hard)
    return dctrl / np.maximum(MINVAL, tau)


def activation_for_force(params: MuscleParams, force, length, velocity) -> np.ndarray:
    """The activation in [0, 1] whose force at this length and velocity is `force`."""
    g = gain(params, length, velocity)
    b = bias(params, length)
    safe = np.where(g < -MINVAL, g, -1.0)
    act = np.where(g < -MINVAL, (force - b) / safe, 0.0)
    return np.clip(act, 0.0, 1.0)


def control_for_activation(params: MuscleParams, target, act, dt: float) -> np.ndarray:
    """Invert one Euler step of the activation dynamics: u with act + dt·ȧ(u, act) = target.

    Exact for muscles without smoothing (dynprm[2] = 0); the result is clipped to the
    control range, so a target out of reach in one step gets the nearest control.
    """
    tau_act, tau_deact = time_constants(params, act)
    tau = np.where(target > act, tau_act, tau_deact)
    u = act + (target - act) * tau / dt
    return np.clip(u, params.ctrlrange[:, 0], params.ctrlrange[:, 1])
