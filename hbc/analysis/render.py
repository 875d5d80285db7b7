"""Replaying a recorded trial with MuJoCo's offscreen renderer: one frame as PNG, or MP4.

The body takes each frame's recorded joint state; drawn over it are the CoM's ground
projection trail, the support polygon of the heel and toe points in contact, the time, and
optionally the muscles (some highlighted) and the hip exoskeleton. The camera follows the
CoM. Rendering is headless: MUJOCO_GL=egl (Mesa's libegl1) by default, or osmesa.
"""

from __future__ import annotations

import json
import os
import shlex
import sys
import time
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

if "mujoco" not in sys.modules:  # MuJoCo picks its OpenGL backend when first imported
    os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image, ImageDraw, ImageFont  # noqa: E402

from hbc.core.errors import HbcError, no_gl_backend  # noqa: E402
from hbc.model import support  # noqa: E402
from hbc.model.mujoco_tools import object_id  # noqa: E402
from hbc.records.database import connect_results  # noqa: E402
from hbc.records.tables import atomic_write, frames_path, metadata, read_table  # noqa: E402

TRAIL_RGBA = (1.0, 0.45, 0.0, 1.0)
POLYGON_RGBA = (0.1, 0.7, 0.2, 1.0)
HIGHLIGHT_RGBA = (0.95, 0.1, 0.1, 1.0)
MUTED_RGBA = (0.75, 0.72, 0.68, 0.35)  # the other muscles, beside highlighted ones
EXO_RGBA = (0.15, 0.25, 0.6, 0.9)
HIDDEN_GROUP = 5  # tendons not shown are moved to this visual group, which is switched off


@dataclass
class View:
    width: int = 640
    height: int = 480
    distance: float = 3.2
    azimuth_offset: float = 35.0  # degrees from straight in front of the body
    elevation: float = -12.0
    muscles: str = "none"  # none | highlighted | all: tendons drawn (they cost most of a frame)
    highlight: tuple[str, ...] = ()  # actuator names drawn in red
    exo: bool = False  # draw the hip exoskeleton
    trail: bool = True
    polygon: bool = True
    label: str = ""
    marks: dict = field(default_factory=dict)  # event name -> time, written under the clock


def view_of(trial: "Trial", muscles: str = "none", **size) -> View:
    """The view of a recorded trial: its id, outcome and fall events written on it, the
    exoskeleton drawn if the trial had one, and with muscles drawn ("all" or "changed") the
    ones its condition changed in red."""
    changed = tuple(trial.changes.get("muscle_force_scale") or {}) if muscles != "none" else ()
    return View(muscles="highlighted" if muscles == "changed" else muscles, highlight=changed,
                exo=bool(trial.changes.get("exo")), label=f"{trial.row['trial_id']}: {trial.row['outcome']}",
                marks=event_marks(trial.row), **size)


def picked_view(trial: "Trial", pick: dict) -> tuple[View, float | None]:
    """A workflow render's view and time (rule renders): at the trial's `pick["at"]` column, or
    its last frame; where the trial lacks that time, the view says so (`pick["without"]`)."""
    changed = pick.get("muscles") and trial.changes.get("muscle_force_scale")
    view = view_of(trial, "all" if changed else "none")
    at = trial.row.get(pick["at"]) if pick.get("at") else None
    if pick.get("at") and at is None and pick.get("without"):
        view = replace(view, label=f"{view.label}\n{pick['without']}")
    return view, at


@dataclass
class Trial:
    row: dict
    time: np.ndarray
    qpos: np.ndarray
    com: np.ndarray  # (n, 3)
    support_points: np.ndarray  # (n, m, 3)
    in_contact: np.ndarray  # (n, m)

    @property
    def changes(self) -> dict:
        return json.loads(self.row.get("condition_changes") or "{}")


def _trial(row: dict, frames: list[dict], what: str) -> Trial:
    if not frames:
        raise HbcError(f"{what} has no frames")
    m = len(frames[0]["points_in_contact"])
    return Trial(row, np.array([f["time"] for f in frames]), np.array([f["qpos"] for f in frames]),
                 np.array([[f["com_x"], f["com_y"], f["com_z"]] for f in frames]),
                 np.array([f["support_points"] for f in frames], float).reshape(len(frames), m, 3),
                 np.array([f["points_in_contact"] for f in frames], bool))


def load_trial_from(con, trial_sql: str, params: dict | None = None) -> Trial:
    """The first trial a query over the `trials` view picks, with its frames."""
    found = con.sql(trial_sql, params=params or None).pl().to_dicts()
    if not found:
        raise HbcError(f"no trial matches {trial_sql!r} with {params}")
    row = found[0]
    frames = con.sql("SELECT time, qpos, com_x, com_y, com_z, support_points, points_in_contact "
                     "FROM frames WHERE trial_id = $id ORDER BY frame", params={"id": row["trial_id"]}).pl().to_dicts()
    return _trial(row, frames, f"trial {row['trial_id']!r}")


def load_trial(trial: str, results: str | Path = "results", partial: bool = False) -> Trial:
    """A trial by its id from the workflow's results, or an `hbc simulate` output file."""
    path = Path(trial)
    if path.suffix == ".parquet" and path.is_file():
        summary, frames = read_table(path), read_table(frames_path(path))
        ids = [metadata(t).get("record_id") for t in (summary, frames)]
        if ids[0] != ids[1]:
            raise HbcError(f"{path} and {frames_path(path).name} are not from the same run "
                           f"(record ids {ids[0]} and {ids[1]}): simulate the trial again")
        rows = summary.to_pylist()
        if not rows:
            raise HbcError(f"{path}: no trial in the file")
        return _trial(rows[0], frames.to_pylist(), str(path))

    con = connect_results(results, partial)
    if not con.sql("SELECT 1 FROM trials WHERE trial_id = $id", params={"id": trial}).fetchall():
        where = "" if Path(results) == Path("results") else f" --results {shlex.quote(str(results))}"
        raise HbcError(f"no trial {trial!r} under {results} (list them: hbc query{where} "
                       f"\"SELECT trial_id FROM trials\")")
    return load_trial_from(con, "SELECT * FROM trials WHERE trial_id = $id", {"id": trial})


class TrialRenderer:
    def __init__(self, model: mujoco.MjModel, profile, view: View):
        self.model, self.profile, self.view = model, profile, view
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, view.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, view.height)
        self._show_tendons(view)
        try:
            with warnings.catch_warnings():  # GLFW warns as well as failing; the error says why
                warnings.simplefilter("ignore")
                self.renderer = mujoco.Renderer(model, view.height, view.width, max_geom=20000)
        except Exception as e:  # the backend's own errors vary: ImportError, RuntimeError, AttributeError
            raise no_gl_backend(e) from None
        self.data = mujoco.MjData(model)
        self.option = mujoco.MjvOption()
        self.option.flags[mujoco.mjtVisFlag.mjVIS_TENDON] = view.muscles != "none"
        self.option.tendongroup[HIDDEN_GROUP] = 0
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        forward = np.asarray(profile.forward, float)
        self.camera.azimuth = float(np.degrees(np.arctan2(-forward[1], -forward[0]))) + view.azimuth_offset
        self.camera.elevation, self.camera.distance = view.elevation, view.distance
        self.font = ImageFont.load_default(size=max(12, view.height // 24))
        self._exo_segments = self._thigh_segments() if view.exo else []

    def _show_tendons(self, view: View) -> None:
        m = self.model
        highlighted = set()
        for name in view.highlight:
            a = object_id(m, "muscle", name, "render: a muscle to highlight")
            if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_TENDON:
                highlighted.add(int(m.actuator_trnid[a, 0]))
        for t in range(m.ntendon):
            if t in highlighted:
                m.tendon_rgba[t] = HIGHLIGHT_RGBA
                m.tendon_width[t] *= 2.5
            elif view.muscles != "all":
                m.tendon_group[t] = HIDDEN_GROUP
            elif highlighted:
                m.tendon_rgba[t] = MUTED_RGBA

    def _thigh_segments(self) -> list[tuple[int, int]]:
        """(hip joint, knee body) per side: the device's cuffs run down the upper thigh."""
        m, out = self.model, []
        for side in ("left", "right"):
            j = m.joint(self.profile.raw["hip_flexion"][side])
            femur = int(j.bodyid[0])
            children = [b for b in range(m.nbody) if m.body_parentid[b] == femur]
            if children:
                out.append((int(j.id), children[0]))
        return out

    def _add_connector(self, kind, a, b, width, rgba):
        """A line (width in pixels) or capsule (radius in m) from a to b, added to the scene."""
        scn = self.renderer.scene
        if scn.ngeom >= scn.maxgeom:
            return
        g = scn.geoms[scn.ngeom]
        mujoco.mjv_initGeom(g, kind, np.zeros(3), np.zeros(3), np.eye(3).ravel(), np.asarray(rgba, np.float32))
        mujoco.mjv_connector(g, kind, width, np.asarray(a, float), np.asarray(b, float))
        scn.ngeom += 1

    def _add_line(self, a, b, rgba, width=3.0):
        self._add_connector(mujoco.mjtGeom.mjGEOM_LINE, a, b, width, rgba)

    def _add_capsule(self, a, b, radius, rgba):
        self._add_connector(mujoco.mjtGeom.mjGEOM_CAPSULE, a, b, radius, rgba)

    def frame(self, trial: Trial, k: int) -> np.ndarray:
        m, d, v = self.model, self.data, self.view
        d.qpos[:] = trial.qpos[k]
        d.qvel[:] = 0
        mujoco.mj_forward(m, d)
        self.camera.lookat[:] = [trial.com[k, 0], trial.com[k, 1], max(0.5, 0.8 * trial.com[k, 2])]
        self.renderer.update_scene(d, self.camera, self.option)
        z = 0.003
        if v.trail and k > 0:
            idx = np.unique(np.linspace(0, k, min(k + 1, 400)).astype(int))
            pts = np.column_stack([trial.com[idx, :2], np.full(len(idx), z)])
            for a, b in zip(pts[:-1], pts[1:]):
                self._add_line(a, b, TRAIL_RGBA, 4.0)
        if v.polygon:
            touching = trial.support_points[k][trial.in_contact[k]][:, :2]
            if len(touching) >= 2:
                hull = support.convex_hull(touching)
                for a, b in zip(hull, np.roll(hull, -1, axis=0)):
                    self._add_line([*a, z], [*b, z], POLYGON_RGBA, 3.0)
        for jnt, knee in self._exo_segments:
            hip = d.xanchor[jnt]
            self._add_capsule(hip, hip + 0.4 * (d.xpos[knee] - hip), 0.05, EXO_RGBA)
        if self._exo_segments:
            a, b = (d.xanchor[j] for j, _ in self._exo_segments)
            self._add_capsule(a, b, 0.035, EXO_RGBA)  # the belt across the pelvis
        img = Image.fromarray(self.renderer.render())
        draw = ImageDraw.Draw(img)
        lines = [f"t = {trial.time[k]:5.2f} s"] + [f"{name} {t:.2f} s" for name, t in v.marks.items()
                                                    if t is not None and trial.time[k] >= t]
        if v.label:
            lines.insert(0, v.label)
        draw.multiline_text((10, 8), "\n".join(lines), fill=(255, 255, 255), font=self.font,
                            stroke_width=2, stroke_fill=(0, 0, 0))
        return np.asarray(img)


def frame_indices(times: np.ndarray, fps: float) -> np.ndarray:
    """Recorded frames nearest to 0, 1/fps, 2/fps, ... up to the last recorded time."""
    wanted = np.arange(0.0, times[-1] + 1e-9, 1.0 / fps)
    return np.clip(np.searchsorted(times, wanted - 1e-9), 0, len(times) - 1)


def event_marks(row: dict) -> dict:
    return {"fall onset": row.get("fall_onset_time"), "contact": row.get("contact_time")}


def render(trial: Trial, model, profile, out: str | Path, view: View, fps: float = 30.0,
           at: float | None = None, log=sys.stderr) -> int:
    """Write out (.png: the frame at time `at`, by default the last; .mp4: every 1/fps s).
    Returns the number of frames written."""
    out = Path(out)
    if out.suffix not in (".png", ".mp4"):
        raise HbcError(f"render: --out must end in .png or .mp4, not {out.name!r}")
    if trial.qpos.shape[1] != model.nq:
        raise HbcError(f"render: the trial's frames hold {trial.qpos.shape[1]} joint coordinates, "
                       f"the model {model.nq}: not this trial's model")
    r = TrialRenderer(model, profile, view)
    if out.suffix == ".png":
        k = len(trial.time) - 1 if at is None else int(np.argmin(np.abs(trial.time - at)))
        img = r.frame(trial, k)
        atomic_write(out, lambda tmp: Image.fromarray(img).save(tmp, format="PNG"))
        return 1
    import imageio_ffmpeg

    idx = frame_indices(trial.time, fps)

    def write(tmp):
        writer = imageio_ffmpeg.write_frames(tmp, (view.width, view.height), fps=fps, codec="libx264",
                                             pix_fmt_out="yuv420p", output_params=["-f", "mp4"],
                                             macro_block_size=1, ffmpeg_log_level="error")
        writer.send(None)
        start, last = time.perf_counter(), time.perf_counter()
        try:
            for n, k in enumerate(idx, 1):
                writer.send(np.ascontiguousarray(r.frame(trial, k)))
                if time.perf_counter() - last > 5 or n == len(idx):
                    wall = time.perf_counter() - start
                    log.write(f"render {n}/{len(idx)} frames, sim {trial.time[k]:.2f} s, wall {wall:.0f} s, "
                              f"ETA {wall / n * (len(idx) - n):.0f} s\n")
                    last = time.perf_counter()
        finally:
            writer.close()

    atomic_write(out, write)
    return len(idx)
