"""A training's checkpoint: the agent, its replay buffer, the episode so far and every random
stream, written at a rollout start and read back so that a resumed training ends with the
policy an uninterrupted one would give."""

from __future__ import annotations

import io
import pickle
import random
from pathlib import Path

import mujoco
import numpy as np
import polars as pl
import torch

from hbc.baselines.environment import BalanceEnv
from hbc.baselines.sac_settings import SacSettings
from hbc.records.tables import atomic_write, write_dataframe


def stamp(agent, settings: SacSettings) -> None:
    """What an evaluation needs besides the networks, as the agent's attributes (saved with it:
    stable-baselines3 keeps an agent's plain attributes): how it saw its observations and
    decoded its actions."""
    agent.hbc_action_map, agent.hbc_action_period = settings.action_map, settings.action_period
    normalizer = agent.get_vec_normalize_env()
    if normalizer is not None:
        agent.hbc_observation_normalizer = {"mean": normalizer.obs_rms.mean.tolist(),
                                            "var": normalizer.obs_rms.var.tolist(),
                                            "epsilon": normalizer.epsilon, "clip": normalizer.clip_obs}


def save_policy(agent, settings: SacSettings, path) -> None:
    stamp(agent, settings)
    atomic_write(path, lambda tmp: agent.save(Path(tmp).with_suffix(".zip")) or Path(tmp).with_suffix(".zip").replace(tmp))


def write_checkpoint(path, key: str, agent, env: BalanceEnv, episodes: list, wall_s: float,
                     episode_so_far=(0.0, 0)) -> None:
    zipped = io.BytesIO()
    stamp(agent, env.settings)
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


def read_checkpoint(path, key: str, log) -> dict | None:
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


def write_curve(path, episodes: list) -> None:
    write_dataframe(path, pl.DataFrame(episodes, schema={"episode": pl.Int64, "timesteps": pl.Int64,
                                                         "return": pl.Float64, "seconds": pl.Float64,
                                                         "wall_s": pl.Float64}))


def policy_from_checkpoint(checkpoint, policy_out, curve_out=None) -> int:
    """Write the agent a checkpoint holds as a policy file, and with curve_out its training
    curve so far (train_sac's, one row per episode); returns its decisions so far."""
    with open(checkpoint, "rb") as fh:
        state = pickle.load(fh)
    Path(policy_out).write_bytes(state["agent"])
    if curve_out is not None:
        write_curve(curve_out, state["episodes"])
    return int(state["timesteps"])


def resume(agent_class, state: dict, env: BalanceEnv, wrapped):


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
