"""Controllers behind one interface (hbc/study/registry.py) and the one runner of seeds."""

import numpy as np
import pytest

from hbc.cli import parser
from hbc.core.errors import ConfigError, HbcError
from hbc.study import registry
from hbc.study.runner import run_seed, run_seeds
from hbc.trial.setup import prepare

FAST = {"planner": {"particles": 4, "top_k": 2, "horizon": 0.02, "execution": 0.02, "threads": 1}}


@pytest.fixture(scope="module")
def setup():
    return prepare("myofullbody", values=FAST)


def test_one_registry_serves_the_cli_and_the_baselines():
    simulate = next(a for a in parser()._subparsers._group_actions[0].choices["simulate"]._actions
                    if a.dest == "controller")
    assert simulate.choices == list(registry.CONTROLLERS)
    with pytest.raises(ConfigError, match="unknown controller 'ppo' .known: hbc, posture, passive, sac"):
        registry.check_name("ppo")


def test_a_controller_built_once_gives_every_trial_what_a_fresh_one_gives(setup):
    """reset() leaves nothing of the last trial behind: planner, warm start, rollouts."""
    reused = registry.make("hbc", setup)
    run_seed(setup, 3, 0.06, reused)
    again = run_seed(setup, 8, 0.06, reused)
    fresh = run_seed(setup, 8, 0.06, registry.make("hbc", setup))
    np.testing.assert_array_equal(np.array(again.frames.qpos), np.array(fresh.frames.qpos))
    assert again.frames.plan_cost == fresh.frames.plan_cost


def test_the_start_is_the_seeds_whatever_the_controller(setup):
    """The start state is drawn from the trial's stream before any controller samples from it."""
    starts = [run_seed(setup, 5, 0.01, registry.make(name, setup)).frames.qpos[0]
              for name in ("hbc", "posture", "passive")]
    np.testing.assert_array_equal(starts[0], starts[1])
    np.testing.assert_array_equal(starts[0], starts[2])


def test_passive_sends_no_muscle_control_and_posture_hold_pulls(setup):
    passive = run_seed(setup, 2, 0.1, registry.make("passive", setup))
    posture = run_seed(setup, 2, 0.1, registry.make("posture", setup))
    assert np.all(np.array(passive.frames.activation[-1]) < 0.02)  # activations decay from the start's
    assert np.array(posture.frames.activation[-1]).max() > 0.05
    assert np.isnan(passive.frames.plan_cost).all() and np.isnan(posture.frames.plan_cost).all()


def test_sac_needs_its_policy(setup):
    with pytest.raises(ConfigError, match="needs a trained policy"):
        registry.make("sac", setup)


def test_the_runner_checks_its_input_before_any_trial(setup, tmp_path):
    with pytest.raises(HbcError, match="--seed -1"):
        run_seeds(setup, [1, -1], 0.1)
    with pytest.raises(HbcError, match="--duration 0.01"):
        run_seeds(setup, [1], 0.01)
    (tmp_path / "afile").write_text("x")
    with pytest.raises(HbcError, match="afile is a file"):
        run_seeds(setup, [1], 0.1, trials_out=tmp_path / "afile/t.parquet")
