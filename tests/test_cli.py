import json
import signal
import subprocess
import sys
import time

import mujoco
import pyarrow.parquet as pq
import pytest

from hbc.cli import main
from hbc.model.build import build

from replay import force_mismatch

FAST = ["--set", "planner.particles=4", "--set", "planner.horizon=0.02", "--set", "planner.top_k=2",
        "--set", "planner.execution=0.02"]


def _run(*args):
    return subprocess.run([sys.executable, "-m", "hbc", *args], capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("args, message", [
    (["--model", "robot-dog"], "unknown model or profile 'robot-dog'"),
    (["--set", "planner.particles=-3"], "planner.particles"),
    (["--set", "planner.flux=3"], "unknown config key planner.flux"),
    (["--condition", "zombie"], "unknown condition 'zombie'"),
    (["--duration", "-1"], "--duration"),
    (["--profile", "nowhere.yaml"], "nowhere.yaml: file not found"),
])
def test_bad_input_is_one_line_and_nonzero(tmp_path, capsys, args, message):
    out = tmp_path / "t.parquet"
    assert main(["simulate", "--out", str(out), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_bad_profile_file(tmp_path, capsys):
    bad = tmp_path / "p.yaml"
    bad.write_text("name: x\nmodel: {}\n")
    assert main(["simulate", "--profile", str(bad), "--out", str(tmp_path / "t.parquet")]) == 2
    assert "missing key 'bodies'" in capsys.readouterr().err


def test_short_trial_end_to_end(tmp_path):
    out = tmp_path / "trial.parquet"
    r = _run("simulate", "--seed", "3", "--duration", "0.1", "--out", str(out), *FAST)
    assert r.returncode == 0, r.stderr
    assert "sim" in r.stderr and "best cost" in r.stderr  # progress line
    trial = pq.read_table(out).to_pylist()
    assert len(trial) == 1
    row = trial[0]
    assert row["model"] == "myofullbody" and row["seed"] == 3 and row["condition"] == "healthy"
    assert row["outcome"] in ("quiet", "stood", "fell", "diverged") and row["particles"] == 4
    assert "mujoco" in row["versions"] and len(row["config_hash"]) == 16
    assert {"python", "cpu"} <= json.loads(row["versions"]).keys()
    frames = pq.read_table(tmp_path / "trial.frames.parquet")
    assert frames.num_rows == 51  # 500 Hz over 0.1 s, both ends
    f0 = frames.slice(0, 1).to_pylist()[0]
    assert len(f0["qpos"]) == 129 and len(f0["muscle_force"]) == 416 and len(f0["activation"]) == 416
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_same_seed_same_numbers_other_seed_other_start(tmp_path):
    rows = []
    for name, seed in (("a", 5), ("b", 5), ("c", 6)):
        out = tmp_path / f"{name}.parquet"
        assert main(["simulate", "--quiet", "--seed", str(seed), "--duration", "0.05", "--out", str(out), *FAST]) == 0
        rows.append(pq.read_table(tmp_path / f"{name}.frames.parquet").column("qpos").to_pylist())
    assert rows[0] == rows[1]
    assert rows[0][0] != rows[2][0]


def test_interrupt_leaves_no_output(tmp_path):
    out = tmp_path / "trial.parquet"
    # a shell that starts jobs in the background ignores SIGINT for them; restore it
    p = subprocess.Popen([sys.executable, "-m", "hbc", "simulate", "--duration", "30", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    seen, deadline = "", time.time() + 120
    while time.time() < deadline:  # wait for the first progress line: the trial is running
        seen += p.stderr.read(1)
        if "best cost" in seen or p.poll() is not None:
            break
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "interrupted" in err
    assert list(tmp_path.iterdir()) == []


def test_a_fall_is_recorded_and_the_trial_stops_after_it(tmp_path):
    # a planner that barely plans (one particle, one 4 ms rollout, replanning every 2 s)
    # holds the standing posture only, and the model falls within a few seconds
    out = tmp_path / "fall.parquet"
    args = ["simulate", "--quiet", "--seed", "1", "--duration", "6", "--out", str(out),
            "--set", "planner.particles=1", "--set", "planner.top_k=1", "--set", "planner.horizon=0.004",
            "--set", "planner.execution=2.0", "--set", "stop_after_fall=0.6"]
    assert main(args) == 0
    row = pq.read_table(out).to_pylist()[0]
    assert row["outcome"] == "fell"
    assert 0 < row["fall_onset_time"] < row["contact_time"] < 6
    assert row["fall_duration"] == pytest.approx(row["contact_time"] - row["fall_onset_time"])
    assert row["contact_body_part"] not in (None, "foot")
    assert row["contact_z"] < 0.2
    frames = pq.read_table(tmp_path / "fall.frames.parquet", columns=["time", "com_inside"])
    last = frames.column("time").to_pylist()[-1]
    assert last < 6 and last <= row["first_touch_time"] + 0.6 + 0.01  # stopped after the first touch
    # the impact measures of the fall
    assert row["perturbation"] == "quiet"
    assert row["fall_onset_time"] < row["first_touch_time"] <= row["contact_time"] <= row["first_touch_time"] + 0.5
    assert row["onset_to_touch"] == pytest.approx(row["first_touch_time"] - row["fall_onset_time"])
    assert row["contact_force"] > 100
    model, _, _ = build("myofullbody")
    weight = mujoco.mj_getTotalmass(model) * 9.81
    assert row["contact_force_bw"] == pytest.approx(row["contact_force"] / weight, rel=1e-3)
    assert row["impact_velocity_z"] < 0 and row["impact_speed"] >= abs(row["impact_velocity_z"])
    assert row["contact_com_vz"] < 0  # the body is still coming down at the peak
    touched = [row[f"{r}_touch_time"] for r in ("head", "pelvis", "hand") if row[f"{r}_touched"]]
    assert min(touched, default=row["first_touch_time"]) >= row["first_touch_time"]
    for r in ("head", "pelvis", "hand"):
        assert row[f"{r}_touched"] == (row[f"{r}_touch_time"] is not None)
    assert row["fall_direction"] in ("forward", "backward", "left", "right")
    assert -180 <= row["fall_direction_deg"] <= 180
    assert row["foot_slide"] >= 0
    # every frame's forces belong to its state
    check = force_mismatch(out, tmp_path / "fall.frames.parquet")
    assert check["body_frames"] > 1000
    assert check["contact_share"] <= 0.01 and check["muscle_share"] <= 0.01, check
    assert check["foot_frames"] == 2 * check["frames"] and check["ground_reaction_share"] <= 0.01, check
    assert check["moment_share"] <= 0.01, check
