import mujoco
import numpy as np
import pytest

from hbc.model import muscle
from hbc.model.build import load_model


@pytest.fixture(scope="module", params=["myofullbody", "ms-human-700"])
def model(request, ms_human_path):
    if request.param == "ms-human-700":
        if ms_human_path is None:
            pytest.skip("MS-Human-700 not found (set HBC_MS_HUMAN_700)")
        return load_model("ms-human-700", path=ms_human_path)
    return load_model("myofullbody")


def _random_state(model, rng, n):
    p = muscle.MuscleParams.from_model(model)
    lr = p.lengthrange
    span = lr[:, 1] - lr[:, 0]
    length = lr[:, 0] - 0.3 * span + 1.6 * span * rng.random((n, p.size))
    velocity = rng.normal(0.0, 1.0, (n, p.size))
    act = rng.random((n, p.size))
    ctrl = rng.random((n, p.size)) * 1.2 - 0.1
    return p, length, velocity, act, ctrl


def test_gain_bias_dynamics_match_mujoco(model):
    rng = np.random.default_rng(0)
    p, length, velocity, act, ctrl = _random_state(model, rng, 3)
    g = muscle.gain(p, length, velocity)
    b = muscle.bias(p, length)
    d = muscle.dynamics(p, ctrl, act)
    for s in range(length.shape[0]):
        for j, i in enumerate(p.ids):
            lr = model.actuator_lengthrange[i]
            eg = mujoco.mju_muscleGain(length[s, j], velocity[s, j], lr, model.actuator_acc0[i], model.actuator_gainprm[i, :9])
            eb = mujoco.mju_muscleBias(length[s, j], lr, model.actuator_acc0[i], model.actuator_biasprm[i, :9])
            ed = mujoco.mju_muscleDynamics(ctrl[s, j], act[s, j], model.actuator_dynprm[i, :3])
            for got, want in ((g[s, j], eg), (b[s, j], eb), (d[s, j], ed)):
                assert got == pytest.approx(want, rel=1e-9, abs=1e-12)


def test_bias_uses_its_own_parameters():
    model = load_model("myofullbody")
    p = muscle.MuscleParams.from_model(model)
    differ = np.flatnonzero(np.abs(p.gainprm - p.biasprm).max(axis=1) > 0)
    assert differ.size > 0
    j = differ[0]
    length = np.full(p.size, p.lengthrange[j, 1] * 1.05)
    want = mujoco.mju_muscleBias(length[j], p.lengthrange[j], p.acc0[j], p.biasprm[j])
    assert muscle.bias(p, length)[j] == pytest.approx(want, rel=1e-9)


def test_activation_and_control_inversions_round_trip():
    model = load_model("myofullbody")
    rng = np.random.default_rng(1)
    p, length, velocity, act, _ = _random_state(model, rng, 2)
    length = p.lengthrange[:, 0] + (0.3 + 0.4 * rng.random(length.shape)) * (p.lengthrange[:, 1] - p.lengthrange[:, 0])
    velocity *= 0.05
    target = rng.random(length.shape)
    force = muscle.gain(p, length, velocity) * target + muscle.bias(p, length)
    got = muscle.activation_for_force(p, force, length, velocity)
    ok = muscle.gain(p, length, velocity) < -1e-6
    np.testing.assert_allclose(got[ok], target[ok], rtol=1e-9, atol=1e-9)
    dt = 0.001
    nxt = act + 0.01 * (target - act)  # reachable in one 1 ms step
    u = muscle.control_for_activation(p, nxt, act, dt)
    stepped = act + dt * muscle.dynamics(p, u, act)
    inside = (u > 0) & (u < 1)
    np.testing.assert_allclose(stepped[inside], nxt[inside], rtol=1e-9, atol=1e-12)
    assert inside.mean() > 0.5
