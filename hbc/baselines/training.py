"""SAC's training (stable-baselines3), with DynSyn's agent on muscle groups: within the budget,
with checkpoints a killed training resumes from and snapshots along the way."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import sys
import time
from pathlib import Path

import torch
from stable_baselines3 import SAC
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.utils import LinearSchedule
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

from hbc.baselines import checkpoints
from hbc.baselines.dynsyn import DynSynSettings
from hbc.baselines.dynsyn_policy import DynSynPolicy, DynSynSAC
from hbc.baselines.environment import BalanceEnv
from hbc.baselines.sac_settings import SacSettings
from hbc.trial.setup import TrialSetup


def train_sac(setup: TrialSetup, settings: SacSettings, policy_out, curve_out, log=sys.stderr,
              groups: list[list[int]] | None = None, dynsyn=None, checkpoint=None,
              checkpoint_every: int = 10_000, snapshots=None, snapshot_every: int = 100_000) -> dict:
    """Train within the budget; write the policy (.zip) and the training curve (one row per
    episode). With muscle groups: DynSyn (hbc/baselines/dynsyn.py) with dynsyn's DynSynSettings.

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
    if snapshots is not None and snapshot_every < 1:
        raise ValueError(f"snapshot_every={snapshot_every}: expected a positive number of decisions")
    torch.set_num_threads(1)
    env = BalanceEnv(setup, settings)
    wrapped = Monitor(env)  # what stable-baselines3 would wrap it in; a resumed run resets it
    if settings.normalize_observations:
        monitored = wrapped
        wrapped = VecNormalize(DummyVecEnv([lambda: monitored]), norm_obs=True, norm_reward=False)
    agent_name = "sac" if groups is None else "dynsyn"
    if groups is None:
        agent_class, extra = SAC, {}
    else:
        dynsyn = dynsyn or DynSynSettings()
        agent_class = DynSynSAC
        extra = dict(weight_amp=dynsyn.weight_amp, weight_start=dynsyn.weight_start)
    key = training_key(setup, settings, agent_name, groups, dynsyn)
    resumed = checkpoints.read_checkpoint(checkpoint, key, log)
    episodes, wall_before = (resumed["episodes"], resumed["wall_s"]) if resumed else ([], 0.0)
    start = time.perf_counter() - wall_before

    if resumed:
        agent = checkpoints.resume(agent_class, resumed, env, wrapped)
        log.write(f"{agent_name}: resumed from {checkpoint} at {agent.num_timesteps} steps\n")
    else:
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
    # SB3's default logger makes an empty SB3-<date> folder in the system's temp folder on
    # every learn(); the training curve is written by Curve instead
    agent.set_logger(Logger(folder=None, output_formats=[]))
    agent.learn(total_timesteps=settings.timesteps - agent.num_timesteps, callback=TrainingProgress(agent, agent_name, settings, env, key, episodes, start, resumed, log,
                                                checkpoint, checkpoint_every, snapshots, snapshot_every),
                reset_num_timesteps=not resumed)
    checkpoints.save_policy(agent, settings, policy_out)
    checkpoints.write_curve(curve_out, episodes)
    if checkpoint is not None:
        Path(checkpoint).unlink(missing_ok=True)
    return {"episodes": len(episodes), "wall_s": time.perf_counter() - start,
            "resumed_at": resumed["timesteps"] if resumed else None}


class TrainingProgress(BaseCallback):
    """Per decision: the episode's return and length, a curve row at each episode's end and a
    progress line every 10 s; at the first rollout start after an episode end (between
    decisions, after the last rollout's gradient steps: the state a resumed run starts from)
    the checkpoint and the snapshot when they are due."""

    def __init__(self, agent, agent_name: str, settings: SacSettings, env: BalanceEnv, key: str, episodes: list,
                 start: float, resumed: dict | None, log, checkpoint, checkpoint_every: int, snapshots,
                 snapshot_every: int):
        super().__init__()
        self.agent, self.agent_name, self.settings, self.env, self.key = agent, agent_name, settings, env, key
        self.episodes, self.start, self.log = episodes, start, log
        self.checkpoint, self.checkpoint_every = checkpoint, checkpoint_every
        self.snapshots, self.snapshot_every = snapshots, snapshot_every
        # the episode a checkpoint was taken in, so far (with train_freq > 1 a rollout, and
        # so a checkpoint, can start inside an episode)
        self.ret, self.len = resumed.get("episode_so_far", (0.0, 0)) if resumed else (0.0, 0)
        self.last = 0.0
        self.saved_at = agent.num_timesteps
        self.snapshot_index = agent.num_timesteps // snapshot_every
        self.episode_ended = False

    def _on_rollout_start(self) -> None:
        agent, settings, log = self.agent, self.settings, self.log
        if (self.checkpoint is not None and self.episode_ended
                and agent.num_timesteps - self.saved_at >= self.checkpoint_every
                and agent.num_timesteps < settings.timesteps):
            checkpoints.write_checkpoint(self.checkpoint, self.key, agent, self.env, self.episodes,
                                         time.perf_counter() - self.start, (self.ret, self.len))
            self.saved_at = agent.num_timesteps
            log.write(f"{self.agent_name} checkpoint at {agent.num_timesteps} steps: {self.checkpoint}\n")
        if (self.snapshots is not None and self.episode_ended
                and agent.num_timesteps // self.snapshot_every > self.snapshot_index
                and agent.num_timesteps < settings.timesteps):
            self.snapshot_index = agent.num_timesteps // self.snapshot_every
            path = Path(self.snapshots) / f"{self.agent_name}_{agent.num_timesteps:07d}.zip"
            checkpoints.save_policy(agent, settings, path)
            log.write(f"{self.agent_name} snapshot at {agent.num_timesteps} steps: {path}\n")
        self.episode_ended = False

    def _on_step(self) -> bool:
        settings = self.settings
        self.ret += float(self.locals["rewards"][0])
        self.len += 1
        if self.locals["dones"][0]:
            self.episodes.append({"episode": len(self.episodes), "timesteps": self.num_timesteps, "return": self.ret,
                                  "seconds": self.len * settings.action_period,
                                  "wall_s": time.perf_counter() - self.start})
            self.ret, self.len = 0.0, 0
            self.episode_ended = True
        if time.perf_counter() - self.last > 10:
            self.last = time.perf_counter()
            wall = self.last - self.start
            eta = wall / max(1, self.num_timesteps) * (settings.timesteps - self.num_timesteps)
            self.log.write(f"{self.agent_name} {self.num_timesteps}/{settings.timesteps} steps, "
                           f"{len(self.episodes)} episodes, wall {wall:.0f} s, ETA {eta:.0f} s\n")
            self.log.flush()
        return True


BEFORE_SETTINGS = {"episode_end": "body_touch", "train_freq": 1, "gradient_steps": 1,
                   "learning_rate_schedule": "constant", "net_arch": (256, 256), "normalize_observations": False}


def training_key(setup: TrialSetup, settings: SacSettings, agent: str, groups, dynsyn) -> str:
    """What makes two trainings the same one: a checkpoint of another is not resumed."""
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
