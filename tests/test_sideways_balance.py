"""benchmarks/sideways_balance.py reads the CoM's sideways offset along the feet's own line
and the more loaded foot's share, on constructed frames of known geometry."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

from sideways_balance import sideways  # noqa: E402


def feet(angle, n=5):
    """Each foot's three points about its centre, the right at -0.1 m and the left at +0.1 m
    along a line turned by angle about the vertical, for n frames."""
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    shape = np.array([[0.0, -0.1], [0.02, 0.1], [-0.02, 0.1]])  # heel, toe, fifth metatarsal
    out = []
    for x in (-0.1, 0.1):
        xy = (shape + [x, 0.0]) @ turn.T
        out.append(np.repeat(np.concatenate([xy, np.zeros((3, 1))], axis=1)[None], n, axis=0))
    return out, turn


@pytest.mark.parametrize("angle", [0.0, np.pi / 2, 2.5])
def test_the_offset_is_measured_along_the_feet_whichever_way_the_body_faces(angle):
    (right, left), turn = feet(angle)
    sideways_mm = np.array([0.0, 10.0, -30.0, 20.0, 5.0])
    com = np.column_stack([sideways_mm / 1000, np.full(5, 0.04)]) @ turn.T  # 40 mm forward is not sideways
    out = sideways(right, left, com, np.full(5, 400.0), np.full(5, 400.0))
    assert out["lateral_offset_max_mm"] == pytest.approx(30.0)
    assert out["lateral_offset_median_mm"] == pytest.approx(10.0)
    assert out["lateral_offset_end_mm"] == pytest.approx(5.0)  # toward the left foot is positive
    assert out["load_share_median"] == pytest.approx(0.5)


def test_the_load_share_is_the_more_loaded_foots_and_skips_unloaded_frames():
    (right, left), _ = feet(0.0)
    right_fz = np.array([300.0, 700.0, 0.0, 200.0, 100.0])
    left_fz = np.array([700.0, 300.0, 0.0, 800.0, 900.0])
    out = sideways(right, left, np.zeros((5, 2)), right_fz, left_fz)
    assert out["load_share_median"] == pytest.approx(np.median([0.7, 0.7, 0.8, 0.9]))


def test_a_missing_frames_file_is_refused_before_any_is_read(tmp_path):
    import subprocess

    script = Path(__file__).resolve().parents[1] / "benchmarks" / "sideways_balance.py"
    out = tmp_path / "run" / "sideways.csv"
    done = subprocess.run([sys.executable, str(script), str(tmp_path / "none.parquet"), "--out", str(out)],
                          capture_output=True, text=True, cwd=script.parent)
    assert done.returncode == 2 and "no frames file" in done.stderr.strip().splitlines()[-1]
    assert not out.parent.exists()
