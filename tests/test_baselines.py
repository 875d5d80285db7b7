import pyarrow.parquet as pq
import pytest

from hbc.baselines import evaluate
from hbc.errors import ConfigError
from hbc.rl import BalanceEnv, SacSettings, train_sac
from hbc.trial_setup import prepare


def test_passive_falls_within_a_second_and_posture_hold_stands_longer(tmp_path):
    passive = evaluate("passive", "myofullbody", None, [1, 2], 2.0, None, tmp_path / "passive.parquet")
    posture = evaluate("posture", "myofullbody", None, [1, 2], 2.0, None, tmp_path / "posture.parquet")
    assert all(r["outcome"] == "fell" and r["standing_time"] < 1.0 for r in passive)
    for p, q in zip(passive, posture):
        assert q["seed"] == p["seed"] and q["standing_time"] > p["standing_time"] + 0.2
    assert pq.read_table(tmp_path / "posture.parquet").num_rows == 2


def test_a_tiny_sac_run_trains_and_evaluates(tmp_path):
    settings = SacSettings(timesteps=60, learning_starts=20, batch_size=16, episode_seconds=0.05)
    done = train_sac(prepare("myofullbody"), settings, tmp_path / "sac.zip", tmp_path / "curve.csv")
    assert done["episodes"] >= 10  # 0.05 s episodes of 5 decisions
    assert (tmp_path / "sac.zip").stat().st_size > 10_000
    lines = (tmp_path / "curve.csv").read_text().splitlines()
    assert lines[0] == "episode,timesteps,return,seconds,wall_s" and len(lines) == done["episodes"] + 1
    rows = evaluate("sac", "myofullbody", None, [3], 0.1, None, tmp_path / "sac.parquet", policy=tmp_path / "sac.zip",
                    sac_settings=settings)
    assert rows[0]["condition"] == "sac" and 0 < rows[0]["standing_time"] <= 0.1


def test_env_rewards_the_alive_bonus_minus_the_cost_and_ends_at_a_fall():
    env = BalanceEnv(prepare("myofullbody"), SacSettings(episode_seconds=3.0))
    obs, _ = env.reset(seed=1)
    assert obs.shape == env.observation_space.shape and env.action_space.shape == (416,)
    rewards, terminated = [], False
    while not terminated and len(rewards) < 300:
        obs, reward, terminated, truncated, _ = env.step(-env.action_space.high)  # all muscles off
        rewards.append(reward)
    assert terminated and len(rewards) < 150  # limp, it is on the ground within 1.5 s
    # upright at first, a step earns more than it costs; falling, it costs more than the bonus
    assert rewards[0] > 0 and rewards[-1] < 0
    # the bonus is what separates the two: without it every step's reward is −cost
    env = BalanceEnv(prepare("myofullbody"), SacSettings(episode_seconds=3.0, alive_bonus=0.0))
    env.reset(seed=1)
    assert env.step(-env.action_space.high)[1] == pytest.approx(rewards[0] - 30.0)


def test_bad_sac_settings():
    with pytest.raises(ConfigError, match="baselines.sac.epochs"):
        SacSettings.from_spec({"epochs": 3})
    with pytest.raises(ConfigError, match="baselines.sac.alive_bonus=-1.*non-negative"):
        SacSettings.from_spec({"alive_bonus": -1})
    assert SacSettings.from_spec({"alive_bonus": 0}).alive_bonus == 0.0
    with pytest.raises(ConfigError, match="unknown baseline controller 'ppo'"):
        evaluate("ppo", "myofullbody", None, [1], 0.1, None, "x.parquet")
