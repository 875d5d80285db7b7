"""`hbc render` on the tiny study's trials, headless, in a process of its own (MuJoCo picks
its OpenGL backend when first imported)."""

import os
import subprocess
import sys

import imageio_ffmpeg
import numpy as np
from PIL import Image

from hbc.study.design import trial_seed

from workflow_util import ROOT

INJURED = f"myofullbody/injured/{trial_seed(1, 'healthy', 0)}"  # config/tiny.yaml: base seed 1, injured has the healthy seeds
EXO_ON = f"myofullbody/exo_on/{trial_seed(1, 'push_test', 0)}"


def render(study, *args, env=None):
    """hbc render in a process of its own, with `env` over this one's environment."""
    return subprocess.run([sys.executable, "-m", "hbc", "render", *args, "--results", str(study / "results")],
                          capture_output=True, text=True, env={**os.environ, **(env or {})}, timeout=300)


def test_video_has_a_frame_every_1_over_fps_seconds(study, tmp_path):
    out = tmp_path / "trial.mp4"
    r = render(study, INJURED, "--out", str(out), "--fps", "100", "--width", "320",
               "--height", "240")
    assert r.returncode == 0, r.stderr
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames == 7  # 0, 0.01, ..., 0.06 s
    assert "render 7/7 frames" in r.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["trial.mp4"]  # no temporary file left


def test_one_frame_is_a_picture_of_the_body(study, tmp_path):
    out = tmp_path / "frame.png"
    r = render(study, EXO_ON, "--out", str(out), "--muscles", "all")
    assert r.returncode == 0, r.stderr
    img = np.asarray(Image.open(out).convert("RGB"), float)
    assert img.shape == (480, 640, 3)
    assert img.std() > 20  # not a blank frame
    # the skeleton is drawn light grey-white in the middle of the frame; the floor is dark
    middle = img[120:400, 240:400].mean(axis=2)
    assert (middle > 180).mean() > 0.02 and (img[440:, :].mean(axis=2) < 120).mean() > 0.5


def test_headless_rendering_needs_no_setting(study, tmp_path):
    out = tmp_path / "frame.png"
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    r = subprocess.run([sys.executable, "-m", "hbc", "render", INJURED, "--out", str(out), "--width", "160",
                        "--height", "120", "--results", str(study / "results")],
                       capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    assert Image.open(out).size == (160, 120)


def test_a_missing_gl_backend_and_an_unknown_trial_are_named(study, tmp_path):
    # glx needs an X display, which a headless machine lacks
    r = render(study, INJURED, "--out", str(tmp_path / "x.png"),
               env={"MUJOCO_GL": "glx", "DISPLAY": ""})
    assert r.returncode == 2
    err = r.stderr.strip().splitlines()
    assert len(err) == 1, r.stderr  # one line, the backend's own message in it cut to its first
    assert err[0].startswith("hbc: error: no OpenGL backend for offscreen rendering (MUJOCO_GL=glx:") and "libegl1" in err[0]
    r = render(study, "myofullbody/healthy/0", "--out", str(tmp_path / "x.png"))
    assert r.returncode == 2 and "no trial 'myofullbody/healthy/0'" in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_the_workflow_renders_its_pictures(study):
    for name in ("fall", "injured", "exo"):
        img = np.asarray(Image.open(study / f"results/figures/render_{name}.png").convert("RGB"), float)
        assert img.std() > 20, name
    log = (study / "results/logs/renders.log").read_text()
    assert "fall: " in log and "at the end" in log  # no tiny-study trial falls to the ground


def test_the_fall_picture_shows_a_fall_at_its_contact_event():
    """A 3 s trial that fell without touching the ground comes first by id; the pick passes it
    over for a fall with a contact event, of the reference condition where one has it."""
    import duckdb

    from hbc.analysis.render import Trial, picked_view

    con = duckdb.connect()
    con.sql("CREATE TABLE trials (trial_id VARCHAR, outcome VARCHAR, condition VARCHAR, contact_time DOUBLE)")
    rows = [("a/curve/1", "fell", "curve", None), ("b/healthy/2", "stood", "healthy", None),
            ("c/pushed/3", "fell", "pushed", 2.4), ("d/healthy/4", "fell", "healthy", 1.7)]
    con.executemany("INSERT INTO trials VALUES (?, ?, ?, ?)", rows)
    sql = (ROOT / "workflow/sql/render_fall.sql").read_text()
    assert con.sql(sql, params={"ref": "healthy"}).fetchall()[0][0] == "d/healthy/4"
    assert con.sql(sql, params={"ref": "curve"}).fetchall()[0][0] == "c/pushed/3"
    con.sql("UPDATE trials SET contact_time = NULL")
    assert con.sql(sql, params={"ref": "healthy"}).fetchall()[0][0] == "d/healthy/4"  # a fall, said to lack its contact

    pick = {"at": "contact_time", "without": "no fall reached a contact event"}
    blank = dict(time=np.zeros(1), qpos=np.zeros((1, 1)), com=np.zeros((1, 3)), support_points=np.zeros((1, 0, 3)),
                 in_contact=np.zeros((1, 0), bool))
    fell = Trial(row={"trial_id": "d", "outcome": "fell", "contact_time": 1.7}, **blank)
    view, at = picked_view(fell, pick)
    assert at == 1.7 and "no fall" not in view.label
    untouched = Trial(row={"trial_id": "a", "outcome": "fell", "contact_time": None}, **blank)
    view, at = picked_view(untouched, pick)
    assert at is None and view.label.endswith("no fall reached a contact event")
