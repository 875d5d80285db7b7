import math

import pytest

from hbc.core.config import effective_config
from hbc.study import job_resources as resources


def test_requests_scale_with_the_planner_work_and_the_trials():
    base = effective_config(None, None)
    one = resources.cpu_seconds("myofullbody", base, 5.0)
    assert one == pytest.approx(5.0 * resources.REFERENCES["myofullbody"].cpu_s_per_sim_s)
    doubled = effective_config(None, {"planner": {"particles": 24}})
    assert resources.cpu_seconds("myofullbody", doubled, 5.0) == pytest.approx(2 * one)
    coarser = effective_config(None, {"planner": {"rollout_timestep": 0.008}})
    assert resources.cpu_seconds("myofullbody", coarser, 5.0) == pytest.approx(one / 2)
    short, long = resources.runtime_minutes("myofullbody", base, 10.0), resources.runtime_minutes("myofullbody", base, 100.0)
    ref = resources.REFERENCES["myofullbody"].cpu_s_per_sim_s
    assert short == resources.STARTUP_MIN + math.ceil(1.5 * 10 * ref / 60)  # whole minutes
    assert long > 9 * (short - resources.STARTUP_MIN)
    assert resources.runtime_minutes("myofullbody", base, 100.0, cores=4) < long


def test_memory_grows_with_held_frames_and_processes():
    small = resources.memory_mb("ms-human-700", 10.0)
    assert small % 100 == 0 and small >= 1.5 * resources.REFERENCES["ms-human-700"].base_mem_mb
    assert resources.memory_mb("ms-human-700", 1000.0) > small + 2 * 3.8 * 900
    assert resources.memory_mb("ms-human-700", 10.0, processes=3) > 2 * small


def test_a_model_of_ones_own_gets_the_slower_models_figures():
    assert resources.reference("my-robot.yaml") == resources.REFERENCES["ms-human-700"]
