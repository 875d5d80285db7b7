"""The deep-RL baseline: SAC (stable-baselines3) on muscle controls, reward = alive bonus −
balance cost per decision, the usual form for standing and locomotion tasks: with −cost alone
every reward is negative and an episode ends at a fall, so falling at once pays best.

The environment is the trial's: the same model, seeded start states and cost, gravity and
contacts as loaded. An episode ends at a fall (a body other than the feet touches the ground,
or the CoM sinks below half its start height) or after `episode_seconds`. The policy acts every
`action_period` seconds and holds its controls in between.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

from .controllers import Controller
from .cost import state_from_arrays, support_point_positions
from .impacts import ground_hits
from .mj import muscle_actuators
from .trial import seeded_start
from .trial_setup import TrialSetup


@dataclass(frozen=True)
class SacSettings:
    timesteps: int = 20000  # policy decisions in training (the budget)
    action_period: float = 0.01  # s between decisions
    episode_seconds: float = 5.0
    learning_starts: int = 1000
    buffer_size: int = 100_000
    batch_size: int = 256
    learning_rate: float = 3e-4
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

    @classmethod
    def from_spec(cls, spec: dict | None) -> "SacSettings":
        import dataclasses

        from .errors import ConfigError

        spec = dict(spec or {})
        known = {f.name: f.type for f in dataclasses.fields(cls)}
        for k, v in spec.items():
            if k not in known:
                raise ConfigError(f"unknown config key baselines.sac.{k} (known: {', '.join(sorted(known))})")
            if k == "action_map":
                if v not in ACTION_MAPS:
                    raise ConfigError(f"bad config value baselines.sac.action_map={v!r}: expected one of "
                                      f"{', '.join(ACTION_MAPS)}")
                continue
            zero_ok = k in ("seed", "alive_bonus")  # a bonus of 0: the reward −cost alone
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 or (v == 0 and not zero_ok):
                raise ConfigError(f"bad config value baselines.sac.{k}={v!r}: expected a "
                                  f"{'non-negative' if zero_ok else 'positive'} number")
        ints = {"timesteps", "learning_starts", "buffer_size", "batch_size", "seed"}
        return cls(**{k: v if k == "action_map" else int(v) if k in ints else float(v) for k, v in spec.items()})


def observation(model, data, profile) -> np.ndarray:
    """Joint state (without the root's horizontal position), CoM relative to the feet, CoM velocity."""
    mujoco.mj_subtreeVel(model, data)
    points = support_point_positions(profile, data.xpos[None], data.xmat[None])[0]
    com = data.subtree_com[0] - np.append(points[:, :2].mean(axis=0), points[:, 2].min())
    return np.concatenate([data.qpos[2:], data.qvel, com, data.subtree_linvel[0, :2]]).astype(np.float32)


def fallen(model, data, profile, start_com_height: float) -> bool:
    """A body other than the feet touches the ground, or the CoM has sunk below half its
    starting height. (The CoM leaving the support polygon is not enough: it often returns,
    and the first steps stand on one foot while the start posture settles.)"""
    if not set(ground_hits(model, data)[1].tolist()) <= set(profile.feet):
        return True
    return data.subtree_com[0, 2] < 0.5 * start_com_height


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
        terminated = fallen(m, d, self.profile, self.start_height)
        truncated = d.time >= self.settings.episode_seconds
        return obs, reward, terminated, truncated, {}


ACTION_MAPS = ("linear", "sigmoid")


def controls_of(action, action_map: str = "sigmoid") -> np.ndarray:
    """A policy's actions in [−1, 1] as muscle controls in [0, 1] (SacSettings.action_map)."""
    a = np.asarray(action, float)
    if action_map == "sigmoid":
        return 1.0 / (1.0 + np.exp(-5.0 * (a - 0.5)))
    return np.clip(0.5 * (a + 1.0), 0.0, 1.0)


def train_sac(setup: TrialSetup, settings: SacSettings, policy_out, curve_out, log=sys.stderr,
              groups: list[list[int]] | None = None, dynsyn=None) -> dict:
    """Train within the budget; write the policy (.zip) and the training curve (one row per
    episode). With muscle groups: DynSyn (hbc/dynsyn.py) with dynsyn's DynSynSettings."""
    import polars as pl
    import torch
    from stable_baselines3 import SAC
    from stable_baselines3.common.callbacks import BaseCallback

    from .records import atomic_write, write_dataframe

    torch.set_num_threads(1)
    env = BalanceEnv(setup, settings)
    agent_name = "sac" if groups is None else "dynsyn"
    episodes, start = [], time.perf_counter()

    class Curve(BaseCallback):
        def __init__(self):
            super().__init__()
            self.ret, self.len, self.last = 0.0, 0, 0.0

        def _on_step(self) -> bool:
            self.ret += float(self.locals["rewards"][0])
            self.len += 1
            if self.locals["dones"][0]:
                episodes.append({"episode": len(episodes), "timesteps": self.num_timesteps, "return": self.ret,
                                 "seconds": self.len * settings.action_period,
                                 "wall_s": time.perf_counter() - start})
                self.ret, self.len = 0.0, 0
            if time.perf_counter() - self.last > 10:
                self.last = time.perf_counter()
                wall = self.last - start
                log.write(f"{agent_name} {self.num_timesteps}/{settings.timesteps} steps, {len(episodes)} episodes, "
                          f"wall {wall:.0f} s, ETA {wall / max(1, self.num_timesteps) * (settings.timesteps - self.num_timesteps):.0f} s\n")
                log.flush()
            return True

    common = dict(learning_rate=settings.learning_rate, buffer_size=settings.buffer_size,
                  learning_starts=settings.learning_starts, batch_size=settings.batch_size, seed=settings.seed,
                  device="cpu", verbose=0)
    if groups is None:
        agent = SAC("MlpPolicy", env, **common)
    else:
        from .dynsyn import DynSynSettings
        from .dynsyn_policy import DynSynPolicy, DynSynSAC

        dynsyn = dynsyn or DynSynSettings()
        agent = DynSynSAC(DynSynPolicy, env, weight_amp=dynsyn.weight_amp, weight_start=dynsyn.weight_start,
                          policy_kwargs={"groups": groups, "weight_log_std": dynsyn.weight_log_std}, **common)
    agent.learn(total_timesteps=settings.timesteps, callback=Curve())
    # saved with the policy (stable-baselines3 keeps an agent's plain attributes), so that an
    # evaluation decodes its actions the way they were learned
    agent.hbc_action_map, agent.hbc_action_period = settings.action_map, settings.action_period
    atomic_write(policy_out, lambda tmp: agent.save(Path(tmp).with_suffix(".zip")) or
                 Path(tmp).with_suffix(".zip").replace(tmp))
    curve = pl.DataFrame(episodes, schema={"episode": pl.Int64, "timesteps": pl.Int64, "return": pl.Float64,
                                           "seconds": pl.Float64, "wall_s": pl.Float64})
    write_dataframe(curve_out, curve)
    return {"episodes": len(episodes), "wall_s": time.perf_counter() - start}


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

    def reset(self, data, rng):
        self.next_time = -np.inf
        self.u = None

    def step(self, data):
        if data.time >= self.next_time - 1e-9:
            action, _ = self.agent.predict(observation(self.model, data, self.profile), deterministic=True)
            self.u = controls_of(action, self.action_map)
            self.next_time = data.time + self.period
        data.ctrl[self.muscles] = self.u
