"""MuJoCo's muscle model, vectorised over muscles (and any leading batch axes).

Mirrors mju_muscleGain, mju_muscleBias and mju_muscleDynamics: force is
gain(l, v)·act + bias(l), both negative (pulling), each with its own parameter
row (actuator_gainprm, actuator_biasprm).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import mujoco
import numpy as np

from hbc.model.mujoco_tools import muscle_actuators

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
        ids = muscle_actuators(model)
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

    @functools.cached_property
    def gain_curve(self) -> "_Curve":
        return _Curve.of(self, self.gainprm)

    @functools.cached_property
    def bias_curve(self) -> "_Curve":
        return _Curve.of(self, self.biasprm)

    @functools.cached_property
    def curves_share_length(self) -> bool:
        """Whether gain and bias normalise lengths alike (the same range rows, as MuJoCo's
        <muscle> writes them), so one normalised length serves both."""
        g, b = self.gain_curve, self.bias_curve
        return all(np.array_equal(getattr(g, k), getattr(b, k)) for k in ("lo", "lr0", "inv_l0"))

    def peak_force(self, prm: np.ndarray | None = None) -> np.ndarray:
        prm = self.gainprm if prm is None else prm
        force = prm[:, 2]
        return np.where(force < 0, prm[:, 3] / np.maximum(MINVAL, self.acc0), force)


@dataclass(frozen=True)
class _Curve:
    """Constants of one parameter row (gainprm or biasprm), precomputed for speed."""

    lo: np.ndarray  # normalised length at the bottom of the length range
    lr0: np.ndarray  # actuator length at the bottom of the range
    inv_l0: np.ndarray  # 1 / optimal fibre length
    inv_vmax_l0: np.ndarray
    lmin: np.ndarray
    lmax: np.ndarray
    inv_left: np.ndarray  # 1 / (1 - a), a = (lmin + 1) / 2
    inv_right: np.ndarray  # 1 / (b - 1), b = (1 + lmax) / 2
    b: np.ndarray
    fvmax: np.ndarray
    y: np.ndarray  # fvmax - 1
    inv_y: np.ndarray  # 1 / (fvmax - 1)
    force: np.ndarray  # peak force
    fpmax_force: np.ndarray  # fpmax · peak force
    neg_force: np.ndarray  # −force and −fpmax·force: the curves' forces pull
    neg_fpmax_force: np.ndarray

    @classmethod
    def of(cls, params: "MuscleParams", prm: np.ndarray) -> "_Curve":
        lo, hi = prm[:, 0], prm[:, 1]
        lr = params.lengthrange
        l0 = (lr[:, 1] - lr[:, 0]) / np.maximum(MINVAL, hi - lo)
        a, b = 0.5 * (prm[:, 4] + 1), 0.5 * (1 + prm[:, 5])
        force = params.peak_force(prm)
        return cls(lo=lo, lr0=lr[:, 0], inv_l0=1 / np.maximum(MINVAL, l0),
                   inv_vmax_l0=1 / np.maximum(MINVAL, l0 * prm[:, 6]), lmin=prm[:, 4], lmax=prm[:, 5],
                   inv_left=1 / np.maximum(MINVAL, 1 - a), inv_right=1 / np.maximum(MINVAL, b - 1), b=b,
                   fvmax=prm[:, 8], y=prm[:, 8] - 1, inv_y=1 / np.maximum(MINVAL, prm[:, 8] - 1), force=force,
                   fpmax_force=prm[:, 7] * force, neg_force=-force, neg_fpmax_force=-(prm[:, 7] * force))

    def length(self, length):
        return self.lo + (length - self.lr0) * self.inv_l0


def force_length(L: np.ndarray, lmin, lmax, inv_left=None, inv_right=None) -> np.ndarray:
    """MuJoCo's piecewise-quadratic force-length curve. Both halves are the same curve of
    u = distance from the optimum in units of (1 − a) or (b − 1): 1 − u²/2 up to u = 1,
    then (2 − u)²/2, which reaches zero at u = 2, i.e. at lmin or lmax."""
    if inv_left is None:
        inv_left = 1 / np.maximum(MINVAL, 1 - 0.5 * (lmin + 1))
        inv_right = 1 / np.maximum(MINVAL, 0.5 * (1 + lmax) - 1)
    d = L - 1
    u = np.abs(d) * np.where(d < 0, inv_left, inv_right)  # 1 − L is −(L − 1) exactly
    return np.where(u <= 1, 1 - 0.5 * u * u, 0.5 * np.square(np.maximum(2 - u, 0.0)))


def force_velocity(V: np.ndarray, fvmax: np.ndarray, inv_y=None, y=None) -> np.ndarray:
    y = fvmax - 1 if y is None else y
    inv_y = 1 / np.maximum(MINVAL, y) if inv_y is None else inv_y
    # lengthening side saturates at fvmax once V > y
    return np.where(V <= 0, np.square(np.maximum(V + 1, 0.0)), fvmax - np.square(y - np.minimum(V, y)) * inv_y)


def gain(params: MuscleParams, length: np.ndarray, velocity: np.ndarray, L: np.ndarray | None = None) -> np.ndarray:
    """Active force per unit activation (negative), like mju_muscleGain. L: the normalised
    length on the gain curve, if already known."""
    c = params.gain_curve
    fl = force_length(c.length(length) if L is None else L, c.lmin, c.lmax, c.inv_left, c.inv_right)
    fv = force_velocity(velocity * c.inv_vmax_l0, c.fvmax, c.inv_y, c.y)
    return c.neg_force * fl * fv


def bias(params: MuscleParams, length: np.ndarray, L: np.ndarray | None = None) -> np.ndarray:
    """Passive force (negative), like mju_muscleBias, from biasprm. L: the normalised length on
    the bias curve, if already known."""
    c = params.bias_curve
    L = c.length(length) if L is None else L
    x = (L - 1) * c.inv_right
    passive = np.where(L <= c.b, 0.5 * x * x, 0.5 + (L - c.b) * c.inv_right)
    return np.where(L <= 1, 0.0, c.neg_fpmax_force * passive)


def _sigmoid(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (3 * x * (2 * x - 5) + 10)


def time_constants(params: MuscleParams, act: np.ndarray):
    s = 0.5 + 1.5 * np.clip(act, 0.0, 1.0)
    return params.dynprm[:, 0] * s, params.dynprm[:, 1] / s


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


def demanded_activation(params: MuscleParams, force, length, velocity) -> np.ndarray:
    """The activation whose force at this length and velocity is `force`, unbounded: above 1
    the muscle cannot deliver the force (it is saturated); inf where it has no active force
    at all (zero gain: a capacity scaled to 0, or a length outside its force-length curve)
    and the force asks for more pull than its passive force gives."""
    L = params.gain_curve.length(length)
    g = gain(params, length, velocity, L)
    b = bias(params, length, L if params.curves_share_length else None)
    active = g < -MINVAL
    return np.where(active, (force - b) / np.where(active, g, -1.0), np.where(force < b, np.inf, 0.0))


def bounded_activation(demanded) -> np.ndarray:
    """The activation the controller asks for: the demand within [0, 1], and 0 where the muscle
    can give no active force (activating it would change nothing)."""
    return np.clip(np.where(np.isinf(demanded), 0.0, demanded), 0.0, 1.0)


def activation_for_force(params: MuscleParams, force, length, velocity) -> np.ndarray:
    """The activation in [0, 1] whose force at this length and velocity is `force`."""
    return bounded_activation(demanded_activation(params, force, length, velocity))


def control_for_activation(params: MuscleParams, target, act, dt: float) -> np.ndarray:
    """Invert one Euler step of the activation dynamics: u with act + dt·ȧ(u, act) = target.

    Exact for muscles without smoothing (dynprm[2] = 0); the result is clipped to the
    control range, so a target out of reach in one step gets the nearest control.
    """
    tau_act, tau_deact = time_constants(params, act)
    tau = np.where(target > act, tau_act, tau_deact)
    u = act + (target - act) * tau / dt
    return np.clip(u, params.ctrlrange[:, 0], params.ctrlrange[:, 1])
