"""The deep-RL baseline: SAC (stable-baselines3) on muscle controls, reward = alive bonus −
balance cost per decision, the usual form for standing and locomotion tasks: with −cost alone
every reward is negative and an episode ends at a fall, so falling at once pays best.

The environment is the trial's: the same model, seeded start states and cost, gravity and
contacts as loaded. An episode ends at a fall (a body other than the feet touches the ground,
or the CoM sinks below half its start height; with `episode_end: unhealthy` already when the
CoM leaves the feet's support polygon or sinks below `healthy_com_height`) or after
`episode_seconds`. The policy acts every
`action_period` seconds and holds its controls in between.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

from . import support
from .controller_interface import Controller
from .cost import state_from_arrays
from .impacts import ground_hits
from .limits import check_range
from .mj import muscle_actuators
from .trial import seeded_start
from .trial_setup import TrialSetup


SAC_RANGES = {"timesteps": "decisions", "learning_starts": "decisions", "buffer_size": "buffer_size",
              "batch_size": "batch_size", "train_freq": "decisions", "gradient_steps": "gradient_steps",
              "seed": "seed", "learning_rate": "learning_rate", "alive_bonus": "bonus",
              "action_period": "horizon", "episode_seconds": "duration", "healthy_com_height": "share"}


@dataclass(frozen=True)
class SacSettings:
    timesteps: int = 20000  # policy decisions in training (the budget)
    action_period: float = 0.01  # s between decisions
    episode_seconds: float = 5.0
    learning_starts: int = 1000
    buffer_size: int = 100_000
    batch_size: int = 256
    learning_rate: float = 3e-4
    # gradient steps after every train_freq decisions (after learning_starts); 1 and 1 is
    # stable-baselines3's default, one step a decision. DynSyn's full-body configurations (its
    # public code, which the paper's RL training used) take 4 steps per step of 80 parallel
    # environments, 1 per 20 decisions: train_freq 80, gradient_steps 4 here, with one
    # environment. A gradient step costs about 40 ms on a core, a decision's physics about 7 ms
    train_freq: int = 1
    gradient_steps: int = 1
    seed: int = 0
    # per decision while the episode lasts; above almost every standing step's cost: in the
    # 40-pair study's 100 standing MyoFullBody trials under HBC the cost of a frame after 0.5 s
    # was 10.7-12.0 (median), 19.4-22.3 (99th percentile), at most 34.2 (docs/status.md), and a
    # falling body's rises past 50 within 0.3 s
    alive_bonus: float = 30.0
    # how an action in [−1, 1] becomes a muscle control: `sigmoid`, u = 1 / (1 + exp(−5 (a −
    # 0.5))), MyoSuite's normalisation that DynSyn's code uses, a ≈ 0 giving 0.08; `linear`, u =
    # (a + 1) / 2, so an untrained policy (a ≈ 0) drives every muscle at half activation. At the
    # default study's budget, on 20 seeds, sigmoid made DynSyn stand 0.58 s (median) instead of
    # 0.11 s (groups built before the root-hold fix; 0.23 s after it) and left SAC at 0.06-0.07 s
    # (docs/status.md)
    action_map: str = "sigmoid"
    # when an episode ends besides its time limit: `body_touch`, at a body other than the feet
    # touching the ground or the CoM sinking below half its start height; `unhealthy`, also
    # when the CoM leaves the feet's support polygon (the hull of every heel and toe point, in
    # contact or not) or sinks below healthy_com_height × its start height, as Gymnasium's
    # Humanoid ends an episode when its torso leaves healthy_z_range, so that a fall's costly
    # stretch (a collapsing body's cost passes the bonus at about 0.96 of its start height)
    # does not make the shortest episode the best paid. Measured with the paper config's
    # settings, one training each (docs/status.md, session 36): `unhealthy` stood SAC shorter
    # at 20,000 and 50,000 decisions and DynSyn shorter at 20,000, longer at 50,000; with a
    # bonus of 100 at the default budget, over 8 training seeds, neither agent measurably
    # longer (session 37). So the default stays
    episode_end: str = "body_touch"
    # of the start CoM height; HBC's MyoFullBody trials that stood their pushes kept 0.975 or
    # more (the push curve's 56 standing trials)
    healthy_com_height: float = 0.9
    # DynSyn's full-body configurations, for its SAC and DynSyn agents alike, train with a
    # learning rate falling linearly to 0 over the budget from 1e-3, networks of [512, 300] and
    # observations normalised by their running mean and spread, clipped at ±10
    # (stable-baselines3's VecNormalize). Here by default stable-baselines3's: a constant rate,
    # [256, 256], raw observations
    learning_rate_schedule: str = "constant"  # or `linear`: learning_rate × the budget's share left
    net_arch: tuple[int, ...] = (256, 256)  # hidden layers of the actor and of each critic
    normalize_observations: bool = False

    @classmethod
    def from_spec(cls, spec: dict | None) -> "SacSettings":
        import dataclasses

        from .errors import ConfigError

        spec = dict(spec or {})
        known = {f.name: f.type for f in dataclasses.fields(cls)}
        for k, v in spec.items():
            if k not in known:
                raise ConfigError(f"unknown config key baselines.sac.{k} (known: {', '.join(sorted(known))})")
            if k in CHOICES:
                if v not in CHOICES[k]:
                    raise ConfigError(f"bad config value baselines.sac.{k}={v!r}: expected one of "
                                      f"{', '.join(CHOICES[k])}")
                continue
            if k == "normalize_observations":
                if not isinstance(v, bool):
                    raise ConfigError(f"bad config value baselines.sac.{k}={v!r}: expected true or false")
                continue
            if k == "net_arch":
                if (not isinstance(v, (list, tuple)) or not v
                        or not all(isinstance(n, int) and not isinstance(n, bool) and n > 0 for n in v)):
                    raise ConfigError(f"bad config value baselines.sac.net_arch={v!r}: expected a list of "
                                      "layer widths, positive whole numbers")
                continue
            zero_ok = k in ("seed", "alive_bonus")  # a bonus of 0: the reward −cost alone
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 or (v == 0 and not zero_ok):
                raise ConfigError(f"bad config value baselines.sac.{k}={v!r}: expected a "
                                  f"{'non-negative' if zero_ok else 'positive'} number")
            if k == "healthy_com_height" and v > 1:
                raise ConfigError(f"bad config value baselines.sac.healthy_com_height={v!r}: expected a share of "
                                  "the start CoM height, in (0, 1]")
        ints = {"timesteps", "learning_starts", "buffer_size", "batch_size", "seed", "train_freq", "gradient_steps"}
        for k in ints & spec.keys():
            if not math.isfinite(spec[k]) or spec[k] != int(spec[k]):
                raise ConfigError(f"bad config value baselines.sac.{k}={spec[k]!r}: expected a whole number")
        for k, v in spec.items():  # every number finite and in its range (hbc/limits.py)
            if k in SAC_RANGES:
                check_range(f"baselines.sac.{k}", v, SAC_RANGES[k], label="bad config value")
            elif k == "net_arch":
                for width in v:
                    check_range("baselines.sac.net_arch", width, "layer_width", label="bad config value")
        as_is = set(CHOICES) | {"normalize_observations"}
        return cls(**{k: v if k in as_is else tuple(v) if k == "net_arch" else int(v) if k in ints else float(v)
                      for k, v in spec.items()})


def observation(model, data, profile) -> np.ndarray:
    """Joint state (without the root's horizontal position), CoM relative to the feet, CoM velocity."""
    mujoco.mj_subtreeVel(model, data)
    points = support.support_point_positions(profile, data.xpos[None], data.xmat[None])[0]
    com = data.subtree_com[0] - np.append(points[:, :2].mean(axis=0), points[:, 2].min())
    return np.concatenate([data.qpos[2:], data.qvel, com, data.subtree_linvel[0, :2]]).astype(np.float32)


def fallen(model, data, profile, start_com_height: float, settings: SacSettings, support_points: np.ndarray) -> bool:
    """A body other than the feet touches the ground, or the CoM has sunk below half its
    starting height; with episode_end `unhealthy`, also the CoM below healthy_com_height of
    its start height or outside the hull of the support points (m, 3), every one whether it
    touches or not. (The evaluation's live polygon would end nearly every episode at once:
    the first steps stand on one foot while the start posture settles.)"""
    if not set(ground_hits(model, data)[1].tolist()) <= set(profile.feet):
        return True
    com = data.subtree_com[0]
    if com[2] < 0.5 * start_com_height:
        return True
    if settings.episode_end == "unhealthy":
        return (com[2] < settings.healthy_com_height * start_com_height
                or not support.contains(support.convex_hull(support_points[:, :2]), com[:2]))
    return False


class BalanceEnv(gym.Env):
    def __init__(self, setup: TrialSetup, settings: SacSettings):
        model, profile = setup.model, setup.profile
        self.model, self.profile, self.settings = model, profile, settings
        self.kin = setup.kinematics
        self.cost = setup.cost
        self.muscles = muscle_actuators(model)
        self.substeps = max(1, int(round(settings.action_period / model.opt.timestep)))
        self.rng = np.random.default_rng(settings.seed)
        self.data = seeded_start(model, profile, self.rng, self.kin)
        self.start_height = float(self.data.subtree_com[0, 2])
        n = observation(model, self.data, profile).size
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (len(self.muscles),), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.data = seeded_start(self.model, self.profile, self.rng, self.kin)
        self.start_height = float(self.data.subtree_com[0, 2])
        return observation(self.model, self.data, self.profile), {}

    def step(self, action):
        m, d = self.model, self.data
        d.ctrl[self.muscles] = controls_of(action, self.settings.action_map)
        for _ in range(self.substeps):
            mujoco.mj_step(m, d)
        if not np.isfinite(d.qpos).all():
            return np.zeros(self.observation_space.shape, np.float32), -1e3, True, False, {"diverged": True}
        obs = observation(m, d, self.profile)
        s = state_from_arrays(self.profile, d.xpos[None], d.xmat[None], d.subtree_com[None], d.qpos[None],
                              d.subtree_linvel[None, 0, :2], d.qvel[None])
        reward = self.settings.alive_bonus - float(self.cost(s)[0])
        terminated = fallen(m, d, self.profile, self.start_height, self.settings, s.support_points[0])
        truncated = d.time >= self.settings.episode_seconds
        return obs, reward, terminated, truncated, {}


ACTION_MAPS = ("linear", "sigmoid")
EPISODE_ENDS = ("body_touch", "unhealthy")
LEARNING_RATE_SCHEDULES = ("constant", "linear")
CHOICES = {"action_map": ACTION_MAPS, "episode_end": EPISODE_ENDS, "learning_rate_schedule": LEARNING_RATE_SCHEDULES}


def controls_of(action, action_map: str = "sigmoid") -> np.ndarray:
    """A policy's actions in [−1, 1] as muscle controls in [0, 1] (SacSettings.action_map)."""
    a = np.asarray(action, float)
    if action_map == "sigmoid":
        return 1.0 / (1.0 + np.exp(-5.0 * (a - 0.5)))
    return np.clip(0.5 * (a + 1.0), 0.0, 1.0)


def train_sac(setup: TrialSetup, settings: SacSettings, policy_out, curve_out, log=sys.stderr,
              groups: list[list[int]] | None = None, dynsyn=None, checkpoint=None,
              checkpoint_every: int = 10_000, snapshots=None, snapshot_every: int = 100_000) -> dict:
    """Train within the budget; write the policy (.zip) and the training curve (one row per
    episode). With muscle groups: DynSyn (hbc/dynsyn.py) with dynsyn's DynSynSettings.

    checkpoint: a file where the training is saved every checkpoint_every decisions, at the
    next rollout start (every train_freq decisions) after an episode end: the agent, its
    replay buffer, the episode so far and every random stream (the environment's start
    states, the physics state, torch's, numpy's and the action space's).
    A training started with a checkpoint of the same training (model, settings, groups) goes
    on from it, and ends with the policy an uninterrupted run would give; a checkpoint of
    another training is replaced. It is removed once the policy is written.

    snapshots: a folder where the policy is also written, as `<agent>_<decisions>.zip`, at the
    same points after every snapshot_every decisions, so that one training gives what the
    agent reaches at each budget on its way (benchmarks/learning_curve.py). Writing one draws
    no random number: the training goes on as it would without."""
    import torch
    from stable_baselines3 import SAC
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.monitor import Monitor

    if snapshots is not None and snapshot_every < 1:
        raise ValueError(f"snapshot_every={snapshot_every}: expected a positive number of decisions")
    torch.set_num_threads(1)
    env = BalanceEnv(setup, settings)
    wrapped = Monitor(env)  # what stable-baselines3 would wrap it in; a resumed run resets it
    if settings.normalize_observations:
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        monitored = wrapped
        wrapped = VecNormalize(DummyVecEnv([lambda: monitored]), norm_obs=True, norm_reward=False)
    agent_name = "sac" if groups is None else "dynsyn"
    if groups is None:
        agent_class, extra = SAC, {}
    else:
        from .dynsyn import DynSynSettings
        from .dynsyn_policy import DynSynPolicy, DynSynSAC

        dynsyn = dynsyn or DynSynSettings()
        agent_class = DynSynSAC
        extra = dict(weight_amp=dynsyn.weight_amp, weight_start=dynsyn.weight_start)
    key = _training_key(setup, settings, agent_name, groups, dynsyn)
    resumed = _read_checkpoint(checkpoint, key, log)
    episodes, wall_before = (resumed["episodes"], resumed["wall_s"]) if resumed else ([], 0.0)
    start = time.perf_counter() - wall_before

    class Curve(BaseCallback):
        def __init__(self):
            super().__init__()
            # the episode a checkpoint was taken in, so far (with train_freq > 1 a rollout, and
            # so a checkpoint, can start inside an episode)
            self.ret, self.len = resumed.get("episode_so_far", (0.0, 0)) if resumed else (0.0, 0)
            self.last = 0.0
            self.saved_at = agent.num_timesteps
            self.snapshot_index = agent.num_timesteps // snapshot_every
            self.episode_ended = False

        def _on_rollout_start(self) -> None:
            # between decisions, after the last rollout's gradient steps: the state a resumed
            # run starts from; only at the first rollout start after an episode end
            if (checkpoint is not None and self.episode_ended
                    and agent.num_timesteps - self.saved_at >= checkpoint_every
                    and agent.num_timesteps < settings.timesteps):
                _write_checkpoint(checkpoint, key, agent, env, episodes, time.perf_counter() - start,
                                  (self.ret, self.len))
                self.saved_at = agent.num_timesteps
                log.write(f"{agent_name} checkpoint at {agent.num_timesteps} steps: {checkpoint}\n")
            if (snapshots is not None and self.episode_ended
                    and agent.num_timesteps // snapshot_every > self.snapshot_index
                    and agent.num_timesteps < settings.timesteps):
                self.snapshot_index = agent.num_timesteps // snapshot_every
                path = Path(snapshots) / f"{agent_name}_{agent.num_timesteps:07d}.zip"
                _save_policy(agent, settings, path)
                log.write(f"{agent_name} snapshot at {agent.num_timesteps} steps: {path}\n")
            self.episode_ended = False

        def _on_step(self) -> bool:
            self.ret += float(self.locals["rewards"][0])
            self.len += 1
            if self.locals["dones"][0]:
                episodes.append({"episode": len(episodes), "timesteps": self.num_timesteps, "return": self.ret,
                                 "seconds": self.len * settings.action_period,
                                 "wall_s": time.perf_counter() - start})
                self.ret, self.len = 0.0, 0
                self.episode_ended = True
            if time.perf_counter() - self.last > 10:
                self.last = time.perf_counter()
                wall = self.last - start
                log.write(f"{agent_name} {self.num_timesteps}/{settings.timesteps} steps, {len(episodes)} episodes, "
                          f"wall {wall:.0f} s, ETA {wall / max(1, self.num_timesteps) * (settings.timesteps - self.num_timesteps):.0f} s\n")
                log.flush()
            return True

    if resumed:
        agent = _resume(agent_class, resumed, env, wrapped)
        log.write(f"{agent_name}: resumed from {checkpoint} at {agent.num_timesteps} steps\n")
    else:
        from stable_baselines3.common.utils import LinearSchedule

        rate = settings.learning_rate
        common = dict(learning_rate=LinearSchedule(rate, 0.0, 1.0) if settings.learning_rate_schedule == "linear"
                      else rate, buffer_size=settings.buffer_size,
                      learning_starts=settings.learning_starts, batch_size=settings.batch_size, seed=settings.seed,
                      train_freq=settings.train_freq, gradient_steps=settings.gradient_steps,
                      device="cpu", verbose=0)
        policy_kwargs = {"net_arch": list(settings.net_arch)}
        if groups is not None:
            policy_kwargs |= {"groups": groups, "weight_log_std": dynsyn.weight_log_std}
            agent = agent_class(DynSynPolicy, wrapped, policy_kwargs=policy_kwargs, **extra, **common)
        else:
            agent = agent_class("MlpPolicy", wrapped, policy_kwargs=policy_kwargs, **common)
    from stable_baselines3.common.logger import Logger

    # SB3's default logger makes an empty SB3-<date> folder in the system's temp folder on
    # every learn(); the training curve is written by Curve instead
    agent.set_logger(Logger(folder=None, output_formats=[]))
    agent.learn(total_timesteps=settings.timesteps - agent.num_timesteps, callback=Curve(),
                reset_num_timesteps=not resumed)
    _save_policy(agent, settings, policy_out)
    _write_curve(curve_out, episodes)
    if checkpoint is not None:
        Path(checkpoint).unlink(missing_ok=True)
    return {"episodes": len(episodes), "wall_s": time.perf_counter() - start,
            "resumed_at": resumed["timesteps"] if resumed else None}


def _save_policy(agent, settings: SacSettings, path) -> None:
    from .records import atomic_write

    _stamp(agent, settings)
    atomic_write(path, lambda tmp: agent.save(Path(tmp).with_suffix(".zip")) or Path(tmp).with_suffix(".zip").replace(tmp))


def _stamp(agent, settings: SacSettings) -> None:
    """What an evaluation needs besides the networks, as the agent's attributes (saved with it:
    stable-baselines3 keeps an agent's plain attributes): how it saw its observations and
    decoded its actions."""
    agent.hbc_action_map, agent.hbc_action_period = settings.action_map, settings.action_period
    normalizer = agent.get_vec_normalize_env()
    if normalizer is not None:
        agent.hbc_observation_normalizer = {"mean": normalizer.obs_rms.mean.tolist(),
                                            "var": normalizer.obs_rms.var.tolist(),
                                            "epsilon": normalizer.epsilon, "clip": normalizer.clip_obs}


BEFORE_SETTINGS = {"episode_end": "body_touch", "train_freq": 1, "gradient_steps": 1,
                   "learning_rate_schedule": "constant", "net_arch": (256, 256), "normalize_observations": False}


def _training_key(setup: TrialSetup, settings: SacSettings, agent: str, groups, dynsyn) -> str:
    """What makes two trainings the same one: a checkpoint of another is not resumed."""
    import dataclasses
    import hashlib
    import json

    sac = dataclasses.asdict(settings)
    if sac["episode_end"] == "body_touch":
        del sac["healthy_com_height"]  # used by the other end only
    # settings added after trainings had checkpoints, at the value every training had before:
    # left out there, so those checkpoints still resume
    for k, before in BEFORE_SETTINGS.items():
        if sac[k] == before:
            del sac[k]
    what = {"agent": agent, "model": setup.profile.name, "nq": setup.model.nq, "nu": setup.model.nu,
            "config": setup.config.digest(), "sac": sac, "groups": groups,
            "dynsyn": dataclasses.asdict(dynsyn) if groups is not None and dynsyn is not None else None}
    return hashlib.sha256(json.dumps(what, sort_keys=True, default=str).encode()).hexdigest()


def _write_checkpoint(path, key: str, agent, env: "BalanceEnv", episodes: list, wall_s: float,
                      episode_so_far=(0.0, 0)) -> None:
    import io
    import pickle
    import random

    import torch

    from .records import atomic_write

    zipped = io.BytesIO()
    _stamp(agent, env.settings)
    agent.save(zipped)
    physics = np.empty(mujoco.mj_stateSize(env.model, mujoco.mjtState.mjSTATE_INTEGRATION))
    mujoco.mj_getState(env.model, env.data, physics, mujoco.mjtState.mjSTATE_INTEGRATION)
    state = {"key": key, "timesteps": agent.num_timesteps, "agent": zipped.getvalue(),
             "replay_buffer": agent.replay_buffer, "last_obs": agent._last_obs, "episodes": list(episodes),
             "wall_s": wall_s, "episode_so_far": episode_so_far, "physics": physics, "start_height": env.start_height,
             "env_rng": env.rng.bit_generator.state, "torch_rng": torch.get_rng_state(),
             "numpy_rng": np.random.get_state(), "python_rng": random.getstate(),
             "action_space_rng": agent.action_space.np_random.bit_generator.state}
    normalizer = agent.get_vec_normalize_env()
    if normalizer is not None:
        state |= {"obs_rms": normalizer.obs_rms, "last_original_obs": agent._last_original_obs}

    def write(tmp):
        with open(tmp, "wb") as fh:
            pickle.dump(state, fh, protocol=pickle.HIGHEST_PROTOCOL)

    atomic_write(path, write)


def _read_checkpoint(path, key: str, log) -> dict | None:
    import pickle

    if path is None or not Path(path).exists():
        return None
    try:
        with open(path, "rb") as fh:
            state = pickle.load(fh)
    except Exception as e:  # a checkpoint that cannot be read is started over, not trusted
        log.write(f"checkpoint {path} unreadable ({type(e).__name__}); training from the start\n")
        return None
    if not isinstance(state, dict) or state.get("key") != key:
        log.write(f"checkpoint {path} is of another training (model, settings or groups); training from the start\n")
        return None
    return state


def _write_curve(path, episodes: list) -> None:
    import polars as pl

    from .records import write_dataframe

    write_dataframe(path, pl.DataFrame(episodes, schema={"episode": pl.Int64, "timesteps": pl.Int64,
                                                         "return": pl.Float64, "seconds": pl.Float64,
                                                         "wall_s": pl.Float64}))


def policy_from_checkpoint(checkpoint, policy_out, curve_out=None) -> int:
    """Write the agent a checkpoint holds as a policy file, and with curve_out its training
    curve so far (train_sac's, one row per episode); returns its decisions so far."""
    import pickle

    with open(checkpoint, "rb") as fh:
        state = pickle.load(fh)
    Path(policy_out).write_bytes(state["agent"])
    if curve_out is not None:
        _write_curve(curve_out, state["episodes"])
    return int(state["timesteps"])


def _resume(agent_class, state: dict, env: "BalanceEnv", wrapped):
    import io
    import random

    import torch

    agent = agent_class.load(io.BytesIO(state["agent"]), env=wrapped, device="cpu")
    wrapped.reset()  # the monitor's; the environment's own state is put back below
    agent.replay_buffer = state["replay_buffer"]
    agent.replay_buffer.device = agent.device
    # loading re-seeds every stream and discards the last observation; put back the ones the
    # checkpoint was taken with, so the run goes on as if it had not stopped
    agent._last_obs = state["last_obs"]
    if "obs_rms" in state:  # the observations' running mean and spread, before that reset
        wrapped.obs_rms = state["obs_rms"]
        agent._last_original_obs = state["last_original_obs"]
    torch.set_rng_state(state["torch_rng"])
    np.random.set_state(state["numpy_rng"])
    random.setstate(state["python_rng"])
    agent.action_space.np_random.bit_generator.state = state["action_space_rng"]
    env.rng.bit_generator.state = state["env_rng"]
    mujoco.mj_setState(env.model, env.data, state["physics"], mujoco.mjtState.mjSTATE_INTEGRATION)
    mujoco.mj_forward(env.model, env.data)
    env.start_height = state["start_height"]
    return agent


class SacController(Controller):
    """A trained policy (SAC's, or DynSyn's with dynsyn true) as a trial's controller: it
    decides every action_period seconds and holds its muscle controls in between. The action
    map and period are the policy's own, as it was trained; settings give them only for a
    policy file that does not record them."""

    def __init__(self, setup: TrialSetup, path, settings: SacSettings | None = None, dynsyn: bool = False):
        if dynsyn:
            from .dynsyn_policy import DynSynSAC as agent_class
        else:
            from stable_baselines3 import SAC as agent_class

        settings = settings or SacSettings()
        self.agent = agent_class.load(path, device="cpu")
        self.model, self.profile = setup.model, setup.profile
        self.muscles = muscle_actuators(setup.model)
        self.period = float(getattr(self.agent, "hbc_action_period", settings.action_period))
        self.action_map = getattr(self.agent, "hbc_action_map", settings.action_map)
        stats = getattr(self.agent, "hbc_observation_normalizer", None)
        self.normalizer = None if stats is None else stats | {"mean": np.asarray(stats["mean"]),
                                                              "var": np.asarray(stats["var"])}

    def reset(self, data, rng):
        self.next_time = -np.inf
        self.u = None

    def step(self, data):
        if data.time >= self.next_time - 1e-9:
            obs = observation(self.model, data, self.profile)
            if self.normalizer is not None:  # as VecNormalize did in training
                n = self.normalizer
                obs = np.clip((obs - n["mean"]) / np.sqrt(n["var"] + n["epsilon"]),
                              -n["clip"], n["clip"]).astype(np.float32)
            action, _ = self.agent.predict(obs, deterministic=True)
            self.u = controls_of(action, self.action_map)
            self.next_time = data.time + self.period
        data.ctrl[self.muscles] = self.u
