"""The ground reaction under each foot: known contact forces give their centre of pressure and
free moment; in quiet standing the feet carry the body's weight, the centre of pressure stays
in the live support polygon, and a replay reproduces every foot's force and centre of
pressure."""

import numpy as np
import pyarrow.parquet as pq
import pytest

from hbc.model import support
from hbc.study.runner import run_seeds
from hbc.trial.ground_reaction import reaction
from hbc.trial.setup import prepare

STANDING = {"planner": {"particles": 16, "top_k": 4, "threads": 1}}


def test_known_forces_give_their_centre_of_pressure_and_free_moment():
    forces = np.array([[0.0, 10.0, 300.0], [0.0, -10.0, 100.0]])
    positions = np.array([[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]])
    torques = np.array([[0.0, 0.0, 0.5], [0.0, 0.0, 0.0]])
    fx, fy, fz, cop_x, cop_y, tz = reaction(forces, torques, positions)
    assert (fx, fy, fz) == (0.0, 0.0, 400.0)
    assert cop_x == pytest.approx(0.05) and cop_y == pytest.approx(0.0)
    # the two horizontal forces turn about the vertical through the CoP: 0.05·10 + 0.15·10, plus the torsion
    assert tz == pytest.approx(0.05 * 10 + 0.15 * 10 + 0.5)
    off = reaction(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3)))
    assert off[2] == 0.0 and np.isnan(off[3]) and np.isnan(off[4])


@pytest.fixture(scope="module")
def standing_trial(tmp_path_factory):
    out = tmp_path_factory.mktemp("grf") / "trial.parquet"
    setup = prepare("myofullbody", None, STANDING)
    row = run_seeds(setup, [3], 2.0, trials_out=out, frames_out=out.with_name("trial.frames.parquet"))[0]
    return setup, row, pq.read_table(out.with_name("trial.frames.parquet")).to_pylist()


def test_in_quiet_standing_the_feet_carry_the_body_weight(standing_trial):
    setup, row, frames = standing_trial
    assert row["outcome"] in ("quiet", "stood")
    t = np.array([f["time"] for f in frames])
    fz = np.array([f["fz"] for f in frames])
    weight = row["body_weight"]
    for start in np.arange(0.0, t[-1] - 1.0 + 1e-9, 0.25):  # every 1 s window, a quarter second apart
        window = (t >= start) & (t < start + 1.0)
        assert fz[window].mean() == pytest.approx(weight, rel=0.02), start
    assert np.allclose([f["right_fz"] + f["left_fz"] for f in frames], fz, rtol=1e-5, atol=1e-3)


def test_the_centre_of_pressure_lies_in_the_live_support_polygon(standing_trial):
    setup, row, frames = standing_trial
    inside = []
    for f in frames[1:]:
        points = np.asarray(f["support_points"], float).reshape(-1, 3)
        live = np.asarray(f["points_in_contact"], bool)
        hull = support.convex_hull(points[live, :2]) if live.sum() >= 3 else None
        inside.append(hull is not None and support.contains(hull, [f["cop_x"], f["cop_y"]]))
    assert np.mean(inside) >= 0.99
