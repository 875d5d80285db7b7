"""One seeded trial: place the body, control it, record its frames."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from typing import Callable

import mujoco
import numpy as np

from hbc.control.interface import Controller
from hbc.core.errors import HbcError
from hbc.model.mujoco_tools import object_id
from hbc.model.profile import Profile
from hbc.model.start import seeded_start
from hbc.trial.frames import FrameRecorder, Frames
from hbc.trial.impacts import GroundTouches
from hbc.trial.setup import TrialSetup

_BAD = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL, mujoco.mjtWarning.mjWARN_BADQACC)


def _diverged(data: mujoco.MjData) -> bool:
    return any(data.warning[w].number for w in _BAD) or not np.isfinite(data.qpos).all()


@dataclass
class TrialResult:
    frames: Frames
    diverged: bool
    wall_time: float
    steps: int
    touches: GroundTouches  # non-foot body–ground touches of every physics step
    body_weight: float  # N
    # share of controlled steps on which a weakened muscle was asked for activation >= 1
    weakened_saturation: float | None
    plans: int  # plans the controller made


class Progress:
    def __init__(self, duration: float, stream=sys.stderr, every: float = 2.0):
        self.duration, self.stream, self.every = duration, stream, every
        self.start = time.perf_counter()
        self.last = -np.inf

    def __call__(self, t: float, best_cost: float, final: bool = False):
        wall = time.perf_counter() - self.start
        if not final and wall - self.last < self.every:
            return
        self.last = wall
        eta = wall / t * (self.duration - t) if t > 0 else float("nan")
        self.stream.write(f"\rsim {t:6.2f}/{self.duration:.2f} s  wall {wall:7.1f} s  "
                          f"ETA {eta:6.0f} s  best cost {best_cost:9.3f}" + ("\n" if final else ""))
        self.stream.flush()


def push_body(model: mujoco.MjModel, profile: Profile, name: str) -> int:
    if name == "pelvis" or (name == "head" and profile.head is not None):
        return getattr(profile, name)
    if name == "head":
        raise HbcError(f"push body 'head': profile {profile.name} has no head (push another body by its name)")
    return object_id(model, "body", name, f"push body {name!r}")


def run_trial(setup: TrialSetup, controller: Controller, seed: int, duration: float,
              progress: Callable | None = None, stop_requested: Callable[[], bool] | None = None) -> TrialResult:
    """The trial's loop: seeded start, then per physics step the condition's pushes, the
    controller's step, the frame's record and the stop (a diverged state, or
    `stop_after_fall` seconds after the first non-foot touch).
    stop_requested: polled every step; when it says so the trial raises KeyboardInterrupt
    there (a Ctrl-C handler sets it, so the interrupt never lands inside numpy or MuJoCo)."""
    model, profile, config, push = setup.model, setup.profile, setup.config, setup.condition.push
    start_wall = time.perf_counter()
    rng = np.random.default_rng(seed)
    pushes = push.schedule(seed, profile.forward) if push else []
    pushed = push_body(model, profile, push.body) if push else -1
    data = seeded_start(model, profile, rng, setup.kinematics)  # drawn before the planner samples
    controller.reset(data, rng)

    dt = model.opt.timestep
    nsteps = int(round(duration / dt))
    frame_stride = max(1, int(round(1.0 / (config.frame_rate * dt))))
    recorder = FrameRecorder(setup, controller)
    frames = recorder.frames
    diverged = False
    touches = GroundTouches(model, profile)

    stop_at = np.inf
    step = 0
    for step in range(nsteps):
        if stop_requested is not None and stop_requested():
            raise KeyboardInterrupt
        if pushes:
            force = sum((f for t0, t1, f in pushes if t0 <= data.time < t1), np.zeros(3))
            data.xfrc_applied[pushed, :3] = force
        mujoco.mj_step1(model, data)
        if _diverged(data):  # MuJoCo's auto-reset replaced the state: nothing of it is the trial's
            diverged = True
            break
        controller.step(data)  # the state it plans from is the one mj_step1 left unchanged
        recording = step % frame_stride == 0
        if recording:
            recorder.record_state(data)
        touching = touches.before_forces(data)
        mujoco.mj_step2(model, data)
        if _diverged(data):  # reset inside mj_step2: its contacts and forces are the reset state's
            touches.discard_pending()
            if recording:
                frames.drop_incomplete()
            diverged = True
            break
        touches.after_forces(data)
        if recording:
            recorder.record_forces(data)
        if progress is not None:
            progress(data.time, controller.plan_cost)
        if touching and config.stop_after_fall >= 0 and stop_at == np.inf:
            stop_at = touches.time[0] + config.stop_after_fall
        if data.time >= stop_at:
            break
    if not diverged:
        mujoco.mj_forward(model, data)
        recorder.record_state(data)
        touches.before_forces(data)
        touches.after_forces(data)
        recorder.record_forces(data)
    if progress is not None:
        progress(data.time, controller.plan_cost, final=True)
    return TrialResult(frames=frames, diverged=diverged, wall_time=time.perf_counter() - start_wall,
                       steps=step + 1, touches=touches, weakened_saturation=controller.weakened_saturation(),
                       plans=controller.plans,
                       body_weight=mujoco.mj_getTotalmass(model) * float(np.linalg.norm(model.opt.gravity)))
