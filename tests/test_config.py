import re

import pytest

from hbc.core.config import HbcConfig, apply_overrides, config_from_dict
from hbc.core.errors import ConfigError


def test_defaults_are_the_papers_cost_weights():
    c = config_from_dict({})
    assert (c.cost.height, c.cost.rotation, c.cost.com_position, c.cost.com_velocity, c.cost.imitation) == (300, 300, 300, 10, 1)
    assert c == HbcConfig()


def test_values_and_overrides_reach_the_config():
    c = config_from_dict(apply_overrides({"planner": {"particles": 8}}, ["planner.horizon=0.5", "controller.kp=100"]))
    assert c.planner.particles == 8 and c.planner.horizon == 0.5 and c.controller.kp == 100.0


@pytest.mark.parametrize("values, message", [
    ({"planner": {"particles": 0}}, "planner.particles"),
    ({"planner": {"particls": 3}}, "unknown config key planner.particls"),
    ({"planner": {"horizon": "long"}}, "planner.horizon"),
    ({"planner": {"top_k": 99}}, "planner.top_k"),
    ({"cost": {"height": -1}}, "cost.height"),
    ({"nonsense": 1}, "unknown config key nonsense"),
    ({"planner": {"warm_start": 1}}, "planner.warm_start"),
    ({"planner": {"replan": "sometimes"}}, "planner.replan='sometimes': must be one of every_execution, on_deviation"),
    ({"planner": {"replan": "on_deviation", "replan_max_interval": 2.0}}, "planner.replan_max_interval=2.0"),
    ({"planner": {"rollout_arms": "folded"}}, "planner.rollout_arms='folded': must be moving or welded"),
    ({"stored_frame_rate": 1000.0}, "stored_frame_rate=1000.0: must be in (0, frame_rate=500.0]"),
])
def test_bad_values_name_the_key(values, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        config_from_dict(values)


def test_digest_follows_the_values():
    a, b = config_from_dict({}), config_from_dict({"planner": {"particles": 17}})
    assert a.digest() == config_from_dict({}).digest() != b.digest()
