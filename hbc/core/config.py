"""Every planner, controller, cost and trial setting, with its default, in one place."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from hbc.core.errors import ConfigError
from hbc.core.limits import check_range, check_threads


@dataclass(frozen=True)
class ControllerConfig:
    kp: float = 3000.0  # N per unit of length error normalised by the muscle's length range
    kd: float = 600.0  # N per (length range / s); N per (m/s) where kd_per_length_range is false
    # f = min(0, (kp·(l* − l) − kd·l̇)/l_range) (true), or the paper's Eq. (kd term not
    # divided): f = min(0, kp·(l* − l)/l_range − kd·l̇) (false)
    kd_per_length_range: bool = True
    # the controller inverts the muscles as the condition left them (true), or as they were
    # before it weakened them (false: the body under-delivers and the planner must make up
    # for it through its rollouts)
    knows_injury: bool = True


REPLAN = ("every_execution", "on_deviation")
EXECUTE = ("mean", "sample")
ROLLOUT_ARMS = ("moving", "welded")


@dataclass(frozen=True)
class PlannerConfig:
    particles: int = 12  # n
    iterations: int = 1  # r
    horizon: float = 0.8  # h, seconds of simulated time per rollout
    execution: float = 0.1  # t_e, seconds the plan is executed before replanning
    rollout_timestep: float = 0.004  # physics step inside rollouts (coarser than the model's)
    top_k: int = 3
    temperature: float = 0.1  # λ, on costs averaged over the horizon
    sigma_scale: float = 1.0  # multiplies the profile's per-joint sampling spread
    sigma_min: float = 0.1  # spread floor, as a fraction of the initial spread
    warm_start: bool = True
    # the target executed until the next plan: the plan's mean ("mean"), or a draw
    # z* ~ N(μ, σ) within the bounds, as the paper's Algorithm 1 writes it ("sample")
    execute: str = "mean"
    # the next plan starts from this plan's σ (the paper's Eq. 4 carried over; with warm_start),
    # or from the profile's σ0 every time (false)
    carry_sigma: bool = False
    include_mean: bool = True  # particle 0 rolls out the current mean
    threads: int = 0  # rollout threads; 0 = all CPUs
    # when to plan again: "every_execution" (the paper: every t_e), or "on_deviation": every
    # t_e, compare the measured CoM with the plan's predicted CoM path (the softmax-weighted
    # path of its top-k rollouts) and plan only when its position or horizontal velocity is
    # off by more than the tolerances, or the plan is replan_max_interval old
    replan: str = "every_execution"
    replan_tolerance: float = 0.015  # m
    replan_velocity_tolerance: float = 0.1  # m/s
    replan_max_interval: float = 0.3  # s
    # "welded": the rollouts step the model with its arms and hands fixed at the natural
    # posture (hbc/control/rollout_model.py; on MyoFullBody 1.9x the simulated seconds per CPU second,
    # 19 of 20 seeds standing against 18 of 20, docs/experiments/performance-and-scale.md); "moving": the trial's model
    rollout_arms: str = "welded"
    # the rollouts run the trial model's noslip post-pass (true) or leave it out (false): over a
    # horizon of under a second the creep it removes is a fraction of a millimetre, and in the
    # rollouts it is nearly all that the post-pass adds to a trial's CPU (MyoFullBody at 60 s: 1.35x
    # the CPU of a trial without noslip when the rollouts run it, 0.99x when they do not, the feet
    # alike, on a 2-seed pilot; docs/experiments/feet.md, "the noslip post-pass")
    rollout_noslip: bool = True
    # seconds the horizon's last state is scored as if held, its CoM moved to its capture point
    # (CoM + v·sqrt(z/g)): a terminal term for a shorter horizon; 0, the paper's cost alone
    terminal_time: float = 0.0


@dataclass(frozen=True)
class CostWeights:
    height: float = 300.0
    rotation: float = 300.0
    com_position: float = 300.0
    com_velocity: float = 10.0
    imitation: float = 1.0
    # not in the paper (0: off): |pelvis yaw from the start's facing| (rad), |q̇| (rad/s) over
    # C_I's joints (as MuJoCo MPC's standing tasks damp joint velocities), and |distance
    # between the feet − the natural posture's| (m), and the mean horizontal travel of the
    # support points from where they stood when the rollout began (m; rollouts only: a plan's
    # steps and slides, 0 for a recorded frame)
    heading: float = 0.0
    joint_velocity: float = 0.0
    stance: float = 0.0
    foot_travel: float = 0.0
    # not in the paper (0: off): 1 − the vertical component of the pelvis's natural-posture up
    # axis, its tilt from the natural posture's (C_R scores the head above the pelvis, which a
    # pelvis tipped forward under a lumbar bent back still satisfies)
    pelvis_tilt: float = 0.0
    # not in the paper (0: off): the mean over the bodies that carry the support points of 1 −
    # the vertical component of each one's natural-posture up axis: a foot rolled onto its edge
    # or tipped moves its planted points though its sole does not slide
    foot_tilt: float = 0.0


@dataclass(frozen=True)
class HbcConfig:
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    cost: CostWeights = field(default_factory=CostWeights)
    frame_rate: float = 500.0  # Hz of the frames a trial records (its events are found on them)
    # Hz of the frames written to the frames files: every k-th recorded frame, k = frame_rate /
    # stored_frame_rate (and the last); 500 keeps them all
    stored_frame_rate: float = 500.0
    # end a trial this many seconds after a body part other than the feet first touches
    # the ground (the contact event lies within 0.5 s of it); negative: run to the end
    stop_after_fall: float = 1.0

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @property
    def stored_every(self) -> int:
        """Every how many recorded frames one is written."""
        return max(1, int(round(self.frame_rate / self.stored_frame_rate)))

    def digest(self) -> str:
        """A hash of the settings that shape results: the rollout thread count does not."""
        values = self.to_dict()
        del values["planner"]["threads"]
        return hashlib.sha256(json.dumps(values, sort_keys=True).encode()).hexdigest()[:16]

    def validate(self) -> "HbcConfig":
        p, c = self.planner, self.controller
        bad = "bad config value"
        for key, kind in (("particles", "particles"), ("iterations", "iterations"), ("horizon", "horizon"),
                          ("execution", "execution"), ("rollout_timestep", "rollout_timestep"),
                          ("temperature", "temperature"), ("sigma_scale", "sigma_scale"),
                          ("terminal_time", "terminal_time")):
            check_range(f"planner.{key}", getattr(p, key), kind, label=bad)
        check_threads("planner.threads", p.threads, label=bad)
        check_range("controller.kp", c.kp, "gain", label=bad)
        check_range("controller.kd", c.kd, "gain", label=bad)
        check_range("frame_rate", self.frame_rate, "frame_rate", label=bad)
        for w in dataclasses.fields(CostWeights):
            check_range(f"cost.{w.name}", getattr(self.cost, w.name), "weight", label=bad)
        checks = [
            (1 <= p.top_k <= p.particles, "planner.top_k", f"must be in [1, particles={p.particles}]", p.top_k),
            (0 <= p.sigma_min <= 1, "planner.sigma_min", "must be in [0, 1]", p.sigma_min),
            (p.replan in REPLAN, "planner.replan", f"must be one of {', '.join(REPLAN)}", p.replan),
            (p.execute in EXECUTE, "planner.execute", f"must be {' or '.join(EXECUTE)}", p.execute),
            (p.rollout_arms in ROLLOUT_ARMS, "planner.rollout_arms", f"must be {' or '.join(ROLLOUT_ARMS)}",
             p.rollout_arms),
            (p.replan_tolerance > 0, "planner.replan_tolerance", "must be > 0", p.replan_tolerance),
            (p.replan_velocity_tolerance > 0, "planner.replan_velocity_tolerance", "must be > 0",
             p.replan_velocity_tolerance),
            (p.replan != "on_deviation" or p.execution <= p.replan_max_interval <= p.horizon,
             "planner.replan_max_interval",
             f"must be in [execution={p.execution}, horizon={p.horizon}]", p.replan_max_interval),
            (0 < self.stored_frame_rate <= self.frame_rate, "stored_frame_rate",
             f"must be in (0, frame_rate={self.frame_rate}]", self.stored_frame_rate),
        ]
        for ok, key, why, value in checks:
            if not ok:
                raise ConfigError(f"{bad} {key}={value!r}: {why}")
        return self


_SECTIONS = {"controller": ControllerConfig, "planner": PlannerConfig, "cost": CostWeights}


def _number(key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"bad config value {key}={value!r}: expected a number")
    if not math.isfinite(value):
        raise ConfigError(f"bad config value {key}={value!r}: must be a finite number")
    return float(value)


class _StrictLoader(yaml.SafeLoader):
    """YAML that refuses a key given twice in one mapping (the last would win silently)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                mark = key_node.start_mark
                raise ConfigError(f"key {key!r} given twice (line {mark.line + 1}, column {mark.column + 1})")
            seen.add(key)
        return super().construct_mapping(node, deep)


def read_yaml(path, what: str, mapping: bool = True):
    """A YAML file hbc reads (configs, profiles): one line naming what is wrong, with the
    line and column where YAML can tell."""
    try:
        text = Path(path).read_bytes().decode("utf-8")
    except OSError as e:
        raise ConfigError(f"cannot read {what} {path}: {e.strerror}") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"{what} {path} is not UTF-8 text (byte {e.start})") from None
    try:
        value = yaml.load(text, Loader=_StrictLoader)
    except ConfigError as e:
        raise ConfigError(f"{what} {path}: {e}") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise ConfigError(f"{what} {path} is not valid YAML{where}: {problem}") from None
    if mapping and value is not None and not isinstance(value, dict):
        raise ConfigError(f"{what} {path}: expected a mapping at the top level, got a {type(value).__name__}")
    return value


def _build(cls, values: dict[str, Any], prefix: str):
    if not isinstance(values, dict):
        raise ConfigError(f"bad config value {prefix.rstrip('.')}: expected a mapping, got {values!r}")
    known = {f.name: f for f in dataclasses.fields(cls)}
    kwargs = {}
    for key, value in values.items():
        if key not in known:
            raise ConfigError(f"unknown config key {prefix}{key} (known: {', '.join(known)})")
        default = known[key].default
        if isinstance(default, bool):
            if not isinstance(value, bool):
                raise ConfigError(f"bad config value {prefix}{key}={value!r}: expected true or false")
        elif isinstance(default, int):
            if isinstance(value, bool) or not isinstance(value, int):
                raise ConfigError(f"bad config value {prefix}{key}={value!r}: expected an integer")
        elif isinstance(default, float):
            value = _number(f"{prefix}{key}", value)
        elif isinstance(default, str) and not isinstance(value, str):
            raise ConfigError(f"bad config value {prefix}{key}={value!r}: expected a string")
        kwargs[key] = value
    return cls(**kwargs)


def config_from_dict(values: dict[str, Any] | None) -> HbcConfig:
    values = dict(values or {})
    kwargs = {}
    for name, cls in _SECTIONS.items():
        kwargs[name] = _build(cls, values.pop(name, {}) or {}, f"{name}.")
    for key in ("frame_rate", "stored_frame_rate", "stop_after_fall"):
        if key in values:
            kwargs[key] = _number(key, values.pop(key))
    if values:
        known = [*_SECTIONS, "frame_rate", "stored_frame_rate", "stop_after_fall"]
        raise ConfigError(f"unknown config key {sorted(values)[0]} (known: {', '.join(known)})")
    return HbcConfig(**kwargs).validate()


def parse_override(text: str) -> tuple[list[str], Any]:
    """'planner.particles=32' -> (['planner', 'particles'], 32)."""
    import yaml

    if "=" not in text:
        raise ConfigError(f"bad --set {text!r}: expected KEY=VALUE, e.g. planner.particles=32")
    key, raw = text.split("=", 1)
    value = yaml.safe_load(raw)
    if isinstance(value, str):  # YAML 1.1 reads 1e8 and nan as text; on a command line they are numbers
        for number in (int, float):
            try:
                return key.strip().split("."), number(value)
            except ValueError:
                pass
    return key.strip().split("."), value


def apply_overrides(values: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    out = json.loads(json.dumps(values or {}))
    for text in overrides:
        path, value = parse_override(text)
        node = out
        for part in path[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ConfigError(f"bad --set {text!r}: {part} is not a section")
        node[path[-1]] = value
    return out


def merged(base: dict[str, Any] | None, over: dict[str, Any] | None) -> dict[str, Any]:
    """Deep merge: `over`'s values win, section by section."""
    out = json.loads(json.dumps(base or {}))
    for key, value in (over or {}).items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = value
    return out


def effective_config(profile_settings: dict[str, Any] | None, values: dict[str, Any] | None) -> HbcConfig:
    """Defaults, then the model profile's settings, then the user's values."""
    return config_from_dict(merged(profile_settings, values))
