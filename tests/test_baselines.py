import numpy as np
import pyarrow.parquet as pq
import pytest

from hbc.baselines.checkpoints import policy_from_checkpoint
from hbc.baselines.dynsyn import DynSynSettings, build_groups, length_similarity, muscle_groups, read_groups
from hbc.baselines.environment import BalanceEnv, controls_of, fallen
from hbc.baselines.sac import SacController
from hbc.baselines.sac_settings import SacSettings
from hbc.baselines.training import train_sac
from hbc.core.errors import ConfigError
from hbc.model.support import support_point_positions
from hbc.study.baselines import evaluate
from hbc.trial.setup import prepare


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


def _policy_parameters(path, agent_class):
    return {k: v.numpy().copy() for k, v in agent_class.load(path, device="cpu").policy.state_dict().items()}


def _killed_after_first_checkpoint(monkeypatch, train):
    from hbc.baselines import checkpoints

    write = checkpoints.write_checkpoint

    def write_then_die(*args, **kwargs):
        write(*args, **kwargs)
        raise KeyboardInterrupt  # the job killed right after its first checkpoint

    monkeypatch.setattr(checkpoints, "write_checkpoint", write_then_die)
    with pytest.raises(KeyboardInterrupt):
        train()
    monkeypatch.setattr(checkpoints, "write_checkpoint", write)


# DynSyn's configuration: its learning-rate schedule, its normalised observations (whose running
# statistics a checkpoint must carry) and networks of another size
DYNSYN_CONFIGURATION = {"learning_rate_schedule": "linear", "normalize_observations": True, "net_arch": (32, 16)}


# train_freq 4: a rollout, and so a checkpoint, starts inside one of the 5-decision episodes
@pytest.mark.parametrize("agent, train_freq, configuration", [("sac", 1, {}), ("dynsyn", 1, {}), ("sac", 4, {}),
                                                              ("sac", 4, DYNSYN_CONFIGURATION)],
                         ids=["sac", "dynsyn", "sac-train_freq-4", "sac-dynsyn-configuration"])
def test_a_stopped_training_resumes_from_its_checkpoint_to_the_uninterrupted_policy(tmp_path, monkeypatch, agent,
                                                                                     train_freq, configuration):
    from stable_baselines3 import SAC

    from hbc.baselines.dynsyn_policy import DynSynSAC

    setup = prepare("myofullbody")
    settings = SacSettings(timesteps=60, learning_starts=20, batch_size=16, episode_seconds=0.05,
                           train_freq=train_freq, gradient_steps=2 if train_freq > 1 else 1, **configuration)
    options = {}
    if agent == "dynsyn":  # its weights start acting at 50 % of the budget, after the checkpoint
        build_groups(setup, DynSynSettings(seconds=0.5), tmp_path / "groups.json")
        options = {"groups": read_groups(tmp_path / "groups.json", setup.model),
                   "dynsyn": DynSynSettings(weight_start=0.5)}
    train_sac(setup, settings, tmp_path / "whole.zip", tmp_path / "whole.csv", **options)

    checkpoint = tmp_path / "policy.checkpoint"

    def train(name="resumed", s=settings):
        return train_sac(setup, s, tmp_path / f"{name}.zip", tmp_path / f"{name}.csv", checkpoint=checkpoint,
                         checkpoint_every=30, **options)

    _killed_after_first_checkpoint(monkeypatch, train)
    assert checkpoint.exists() and not (tmp_path / "resumed.zip").exists()
    so_far = policy_from_checkpoint(checkpoint, tmp_path / "so_far.zip", tmp_path / "so_far.csv")
    assert 30 <= so_far < 60  # the agent as it stands
    agent_class = DynSynSAC if agent == "dynsyn" else SAC
    done = train()
    assert 30 <= done["resumed_at"] < 60 and not checkpoint.exists()
    whole = _policy_parameters(tmp_path / "whole.zip", agent_class)
    resumed = _policy_parameters(tmp_path / "resumed.zip", agent_class)
    assert whole.keys() == resumed.keys() == _policy_parameters(tmp_path / "so_far.zip", agent_class).keys()
    for k in whole:
        np.testing.assert_array_equal(resumed[k], whole[k], err_msg=k)
    curve = [line.rsplit(",", 1)[0] for line in (tmp_path / "whole.csv").read_text().splitlines()]
    assert [line.rsplit(",", 1)[0] for line in (tmp_path / "resumed.csv").read_text().splitlines()] == curve
    # the curve so far: the first episodes of the whole run's, up to the checkpoint
    before = [line.rsplit(",", 1)[0] for line in (tmp_path / "so_far.csv").read_text().splitlines()]
    assert 1 < len(before) < len(curve) and before == curve[:len(before)]
    last_end = int(before[-1].split(",")[1])
    assert last_end == so_far if train_freq == 1 else 0 <= so_far - last_end < 5
    if train_freq > 1:
        assert so_far % train_freq == 0 and so_far != last_end  # inside an episode, as meant

    if configuration:  # the policy a checkpoint holds sees its observations as it learned them
        assert SacController(setup, tmp_path / "so_far.zip").normalizer is not None

    if agent == "sac" and train_freq == 1:  # a checkpoint of another training (here another budget) is not resumed
        _killed_after_first_checkpoint(monkeypatch, lambda: train("x"))
        other = SacSettings(timesteps=40, learning_starts=20, batch_size=16, episode_seconds=0.05)
        assert train("o", other)["resumed_at"] is None and not checkpoint.exists()


def test_snapshots_on_the_way_leave_the_training_as_it_was(tmp_path):
    from stable_baselines3 import SAC

    setup = prepare("myofullbody")
    settings = SacSettings(timesteps=60, learning_starts=20, batch_size=16, episode_seconds=0.05)
    train_sac(setup, settings, tmp_path / "plain.zip", tmp_path / "plain.csv")
    train_sac(setup, settings, tmp_path / "snap.zip", tmp_path / "snap.csv", snapshots=tmp_path, snapshot_every=25)
    snaps = sorted(tmp_path.glob("sac_*.zip"))
    assert [int(p.stem.split("_")[1]) // 25 for p in snaps] == [1, 2]  # one per 25 decisions, not at the end
    plain, snap = _policy_parameters(tmp_path / "plain.zip", SAC), _policy_parameters(tmp_path / "snap.zip", SAC)
    for k in plain:
        np.testing.assert_array_equal(snap[k], plain[k], err_msg=k)
    first = _policy_parameters(snaps[0], SAC)
    assert any(not np.array_equal(first[k], plain[k]) for k in plain)  # the policy as it was then
    assert SacController(setup, snaps[0]).action_map == settings.action_map


def test_a_policy_is_evaluated_with_the_action_map_it_learned_under(tmp_path):
    setup = prepare("myofullbody")
    learned = SacSettings(timesteps=30, learning_starts=20, batch_size=16, episode_seconds=0.05,
                          action_map="linear", action_period=0.02)
    train_sac(setup, learned, tmp_path / "sac.zip", tmp_path / "curve.csv")
    controller = SacController(setup, tmp_path / "sac.zip", SacSettings())  # the defaults: sigmoid, 0.01 s
    assert controller.action_map == "linear" and controller.period == 0.02


def test_dynsyn_configuration_reaches_the_agent_and_its_evaluation(tmp_path):
    import mujoco
    import torch
    from stable_baselines3 import SAC
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from hbc.baselines.environment import observation
    from hbc.model.start import seeded_start

    setup = prepare("myofullbody")
    settings = SacSettings(timesteps=60, learning_starts=20, batch_size=16, episode_seconds=0.05,
                           **DYNSYN_CONFIGURATION)
    train_sac(setup, settings, tmp_path / "sac.zip", tmp_path / "curve.csv")
    agent = SAC.load(tmp_path / "sac.zip", device="cpu")
    widths = lambda net: [m.out_features for m in net if isinstance(m, torch.nn.Linear)]
    assert widths(agent.policy.actor.latent_pi) == [32, 16]
    assert widths(agent.policy.critic.qf0) == [32, 16, 1]
    # the rate falls linearly to 0 over the budget: near its end, a tenth of the start's or less
    assert agent.lr_schedule(1.0) == pytest.approx(3e-4) and agent.lr_schedule(0.0) == 0.0
    assert agent.actor.optimizer.param_groups[0]["lr"] <= 3e-5

    # the evaluation normalises an observation with the training's last statistics, as VecNormalize does
    controller = SacController(setup, tmp_path / "sac.zip")
    stats = controller.normalizer
    env = BalanceEnv(setup, settings)
    normalizer = VecNormalize(DummyVecEnv([lambda: env]), norm_reward=False)
    normalizer.obs_rms.mean, normalizer.obs_rms.var = np.asarray(stats["mean"]), np.asarray(stats["var"])
    assert 0 < np.count_nonzero(normalizer.obs_rms.var != 1.0)  # statistics that were learned
    data = seeded_start(setup.model, setup.profile, np.random.default_rng(5), setup.kinematics)
    mujoco.mj_forward(setup.model, data)
    expected = controls_of(agent.predict(normalizer.normalize_obs(observation(setup.model, data, setup.profile)),
                                         deterministic=True)[0], settings.action_map)
    raw = controls_of(agent.predict(observation(setup.model, data, setup.profile), deterministic=True)[0],
                      settings.action_map)
    controller.reset(data, None)
    controller.step(data)
    np.testing.assert_allclose(data.ctrl[controller.muscles], expected, rtol=1e-6)
    assert not np.allclose(expected, raw, rtol=1e-3)  # so the normalisation made a difference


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


def test_an_unhealthy_end_stops_a_collapse_before_its_costly_stretch():
    setup = prepare("myofullbody")
    ends = {}
    for end in ("body_touch", "unhealthy"):
        env = BalanceEnv(setup, SacSettings(episode_seconds=3.0, episode_end=end))
        env.reset(seed=1)
        rewards, terminated = [], False
        while not terminated:
            _, reward, terminated, _, _ = env.step(-env.action_space.high)  # limp
            rewards.append(reward)
        ends[end] = (rewards, env.data.subtree_com[0, 2] / env.start_height)
    (touch, touch_height), (healthy, healthy_height) = ends["body_touch"], ends["unhealthy"]
    assert healthy == touch[:len(healthy)] and len(healthy) < len(touch) / 2  # the same steps, cut short
    assert 0.85 < healthy_height < 0.9 and touch_height < 0.6  # ended at the healthy height
    assert sum(healthy) > -500 > sum(touch)  # a collapse no longer pays better than a slow fall

    env = BalanceEnv(setup, SacSettings(episode_end="unhealthy"))
    env.reset(seed=1)
    points = support_point_positions(setup.profile, env.data.xpos[None], env.data.xmat[None])[0]
    assert not fallen(setup.model, env.data, setup.profile, env.start_height, env.settings, points)
    # the CoM off the feet: the same state judged against the feet 30 cm further forward
    moved = points + np.array([0.3, 0.0, 0.0])
    assert fallen(setup.model, env.data, setup.profile, env.start_height, env.settings, moved)
    assert not fallen(setup.model, env.data, setup.profile, env.start_height, SacSettings(), moved)


def test_bad_sac_settings():
    with pytest.raises(ConfigError, match="baselines.sac.epochs"):
        SacSettings.from_spec({"epochs": 3})
    with pytest.raises(ConfigError, match="baselines.sac.alive_bonus=-1.*non-negative"):
        SacSettings.from_spec({"alive_bonus": -1})
    assert SacSettings.from_spec({"alive_bonus": 0}).alive_bonus == 0.0
    with pytest.raises(ConfigError, match="baselines.sac.action_map='tanh': expected one of linear, sigmoid"):
        SacSettings.from_spec({"action_map": "tanh"})
    with pytest.raises(ConfigError, match="baselines.sac.episode_end='fall': expected one of body_touch, unhealthy"):
        SacSettings.from_spec({"episode_end": "fall"})
    with pytest.raises(ConfigError, match=r"baselines.sac.healthy_com_height=1.5: .*\(0, 1\]"):
        SacSettings.from_spec({"healthy_com_height": 1.5})
    assert SacSettings.from_spec({"episode_end": "unhealthy", "healthy_com_height": 0.8}).healthy_com_height == 0.8
    with pytest.raises(ConfigError, match="baselines.sac.train_freq=0: expected a positive number"):
        SacSettings.from_spec({"train_freq": 0})
    with pytest.raises(ConfigError, match="baselines.sac.gradient_steps=1.5: expected a whole number"):
        SacSettings.from_spec({"gradient_steps": 1.5})
    with pytest.raises(ConfigError, match="learning_rate_schedule='cosine': expected one of constant, linear"):
        SacSettings.from_spec({"learning_rate_schedule": "cosine"})
    with pytest.raises(ConfigError, match="normalize_observations='yes': expected true or false"):
        SacSettings.from_spec({"normalize_observations": "yes"})
    for bad in ([], [512, 0], [512.5], 512, [True]):
        with pytest.raises(ConfigError, match="baselines.sac.net_arch=.*positive whole numbers"):
            SacSettings.from_spec({"net_arch": bad})
    assert SacSettings.from_spec({"net_arch": [512, 300]}).net_arch == (512, 300)
    dynsyn_ratio = SacSettings.from_spec({"train_freq": 80, "gradient_steps": 4.0})
    assert (dynsyn_ratio.train_freq, dynsyn_ratio.gradient_steps) == (80, 4) and type(dynsyn_ratio.gradient_steps) is int


def test_the_action_maps():
    # linear: an untrained policy's a ≈ 0 is half activation; sigmoid (MyoSuite's): nearly off
    np.testing.assert_allclose(controls_of([-1.0, 0.0, 1.0], "linear"), [0.0, 0.5, 1.0])
    u = controls_of([-1.0, 0.0, 0.5, 1.0])
    np.testing.assert_allclose(u[2], 0.5)
    assert u[0] < 1e-3 and 0.07 < u[1] < 0.08 and 0.92 < u[3] < 0.93 and np.all(np.diff(u) > 0)
    with pytest.raises(ConfigError, match="unknown baseline controller 'ppo'"):
        evaluate("ppo", "myofullbody", None, [1], 0.1, None, "x.parquet")


def test_dynsyn_groups_a_legs_quadriceps_and_keeps_the_sides_apart(tmp_path):
    setup = prepare("myofullbody")
    record = build_groups(setup, DynSynSettings(seconds=2.0), tmp_path / "groups.json")
    groups = read_groups(tmp_path / "groups.json", setup.model)
    assert len(groups) == 119 and sorted(i for g in groups for i in g) == list(range(416))
    by_name = {name: tuple(names) for names in record["names"] for name in names}
    # the vasti span the knee alone, so their lengths move together; left and right knees
    # are moved independently
    assert {"vasint_r", "vaslat_r", "vasmed_r"} <= set(by_name["vasmed_r"])
    assert by_name["vasmed_r"] != by_name["vasmed_l"] and "soleus_r" not in by_name["vasmed_r"]
    assert setup.model.opt.disableflags == prepare("myofullbody").model.opt.disableflags  # contacts back on


def test_dynsyn_similarity_is_the_mean_windowed_cosine_of_normalised_lengths():
    t = np.linspace(0, 1, 200)[:, None]
    lengths = np.hstack([t, 2 * t + 1, 1 - t, np.ones_like(t)])  # same, same scaled, opposite, constant
    s = length_similarity(lengths)
    assert s[0, 1] == pytest.approx(1.0) and s[0, 2] < 0.8 and s[0, 3] == 0.0
    groups, _ = muscle_groups(s, 3)
    assert groups == [[0, 1], [2], [3]]


def test_dynsyn_actor_gives_a_group_one_control_until_its_weights_act():
    import torch as th

    from hbc.baselines.dynsyn_policy import DynSynPolicy, DynSynSAC

    env = BalanceEnv(prepare("myofullbody"), SacSettings(episode_seconds=0.05))
    groups = [list(range(0, 200)), list(range(200, 416))]
    agent = DynSynSAC(DynSynPolicy, env, policy_kwargs={"groups": groups}, learning_starts=10, device="cpu")
    obs = th.as_tensor(env.reset(seed=1)[0])[None]
    u = agent.actor(obs).detach().numpy()[0]
    assert np.ptp(u[:200]) == 0 and np.ptp(u[200:]) == 0 and u[0] != u[200]
    agent.actor.weight_amp.fill_(0.1)
    u = agent.actor(obs, deterministic=True).detach().numpy()[0]
    assert u[1] != u[0] and np.abs(u[:200] / u[0] - 1).max() <= 0.1 + 1e-6
    _, log_prob = agent.actor.action_log_prob(obs)
    assert log_prob.shape == (1,)  # over the two group controls


def test_a_tiny_dynsyn_run_trains_its_weights_in_and_evaluates(tmp_path):
    setup = prepare("myofullbody")
    build_groups(setup, DynSynSettings(seconds=0.5), tmp_path / "groups.json")
    settings = SacSettings(timesteps=60, learning_starts=20, batch_size=16, episode_seconds=0.05)
    train_sac(setup, settings, tmp_path / "dynsyn.zip", tmp_path / "curve.csv",
              groups=read_groups(tmp_path / "groups.json", setup.model), dynsyn=DynSynSettings(weight_start=0.5))
    from hbc.baselines.dynsyn_policy import DynSynSAC

    agent = DynSynSAC.load(tmp_path / "dynsyn.zip", device="cpu")
    assert float(agent.actor.weight_amp) == pytest.approx(0.1)  # grown to its top by the budget's end
    rows = evaluate("dynsyn", "myofullbody", None, [3], 0.1, None, tmp_path / "dynsyn.parquet",
                    policy=tmp_path / "dynsyn.zip", sac_settings=settings)
    assert rows[0]["condition"] == "dynsyn" and 0 < rows[0]["standing_time"] <= 0.1


@pytest.mark.parametrize("spec, message", [
    ({"clusters": 3}, "unknown config key baselines.dynsyn.clusters"),
    ({"groups": 2.5}, "baselines.dynsyn.groups=2.5: expected a whole number"),
    ({"weight_start": 1}, "baselines.dynsyn.weight_start=1: expected a share in"),
    ({"seconds": 0}, "baselines.dynsyn.seconds=0: expected a positive number"),
    ({"seconds": float("inf")}, "baselines.dynsyn.seconds=inf: expected a positive number"),
])
def test_bad_dynsyn_settings(spec, message):
    with pytest.raises(ConfigError, match=message):
        DynSynSettings.from_spec(spec)
    with pytest.raises(ConfigError, match="groups=500: the model has 416 muscles"):
        DynSynSettings(groups=500).group_count(416)
    with pytest.raises(ConfigError, match="controller dynsyn needs a trained policy"):
        evaluate("dynsyn", "myofullbody", None, [1], 0.1, None, "x.parquet")
