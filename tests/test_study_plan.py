"""The study check and the plan of a study's jobs (hbc/study/design.py, hbc/study/plan.py), without Snakemake."""

from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml
from snakemake.utils import validate

from hbc.core.config import merged, read_yaml
from hbc.core.errors import ConfigError, HbcError
from hbc.study import job_resources as resources
from hbc.study.design import check_study, shard_plan
from hbc.study.plan import StudyPlan

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = str(ROOT / "workflow/schemas/config.schema.yaml")


def tiny(extra: str = "") -> dict:
    """config/tiny.yaml with extra YAML merged over it and the schema's defaults filled in."""
    config = merged(read_yaml(ROOT / "config/tiny.yaml", "study config"), yaml.safe_load(extra) or {})
    validate(config, SCHEMA)
    return config


BAD = [
    ("model: robot-dog", "unknown model or profile 'robot-dog'"),
    ("settings: {planner: {particles: 0}}", "planner.particles=0"),
    ("settings: {planner: {horizon: 0.05}}", "planner.horizon=0.05: must be a whole number of steps"),
    ("conditions: {injured: {trials: 1, settings: {planner: {execution: 0.0125}}}}",
     "planner.execution=0.0125: must be a whole number of steps of the model's timestep (0.001 s)"),
    ("conditions: {injured: {trials: 1, muscle_force_scale: {quads.left: 0.5}}}", "no muscle group 'quads.left'"),
    ("analysis: {quiet_conditions: [nope]}", "no condition named 'nope'"),
    ("analysis: {reference_condition: nope}", "no condition named 'nope'"),
    ("conditions: {exo_on: {trials: 1, exo: {kp: 3}}}", "unknown config key conditions.exo_on.exo.kp"),
    ("conditions: {injured: {trials: 1, muscle_force_scale: {recfem_x: 0.5}}}", "no muscle 'recfem_x'"),
    ("conditions: {injured: {trials: 1, muscle_force_scale: {rectus_femoris: 0.5}}}", "needs its side"),
    ("conditions: {injured: {trials: 1, muscle_force_scale: {rectus_femoris.left: .nan}}}",
     "rectus_femoris.left=nan: must be a finite number"),
    ("conditions: {pushed: {trials: 1, push: {times: [0.02], force: 10, duration: 0.01, body: wing}}}",
     "no body 'wing'"),
    ("conditions: {pushed: {trials: 1, push: {times: [5.0], force: 10, duration: 0.01}}}",
     "at or after the trial's end"),
    ("duration: .nan", "duration=nan"),
    ("duration: 0.01", "settles onto the floor"),
    ("exoskeleton: {push_test: {without: nope}}", "push_test.without: no condition named 'nope'"),
    ("exoskeleton: {bounds: {kp_e: [200, 0]}}", "exoskeleton.bounds.kp_e: [200, 0] is not an interval"),
    ("exoskeleton: {tuning: {initial: 5}}", "initial=5 is more than iterations=3"),
    ("exoskeleton: {tuning: {reference: {kp_x: 0}}}", "reference must give exactly"),
    ("exoskeleton: {tuning: {reference: {kp_e: 500}}}", "reference: outside the optimisation bounds"),
    ("baselines: {controllers: [hbc, ppo]}", "unknown controller in baselines.controllers 'ppo' (known: hbc,"),
    ("baselines: {sac: {epochs: 3}}", "unknown config key baselines.sac.epochs"),
    ("push_curve: {levels: [{force: 9, duration: 0.01}, {force: 99, duration: 0.01}], trials: 1, time: 0.5}",
     "conditions.curve_off_random_0.push: a push at 0.5 s, at or after the trial's end"),
    ("push_curve: {levels: [{force: 9, duration: 0.01}, {force: 99, duration: 0.01}], trials: 1, time: 0.07, "
     "duration: 0.07}", "conditions.curve_off_random_0.push: a push at 0.07 s, at or after the trial's end "
     "(duration 0.07 s)"),
    ("conditions: {healthy: {trials: 1, duration: 0.01}}", "conditions.healthy.duration=0.01"),
    ("push_curve: {levels: [{force: 9, duration: 0.01}, {force: 99, duration: 0.01}], trials: 1, time: 0.01, "
     "body: wing}", "conditions.curve_off_random_0.push.body: the model has no body 'wing'"),
]


@pytest.mark.parametrize("bad, message", BAD, ids=[m[:40] for _, m in BAD])
def test_the_study_check_names_what_is_wrong(bad, message):
    with pytest.raises(HbcError) as e:
        StudyPlan(tiny(bad))
    assert message in str(e.value) and "\n" not in str(e.value)


def test_a_key_given_twice_in_a_config_file_is_named(tmp_path):
    twice = tmp_path / "twice.yaml"
    twice.write_text("conditions: {healthy: {trials: 1}, healthy: {trials: 2}}\n")
    with pytest.raises(ConfigError, match="key 'healthy' given twice"):
        check_study(tiny(), [twice])


def test_a_damaged_shard_is_named_with_how_to_rebuild_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shard = Path("results/frames/condition=healthy/shard-0.parquet")
    shard.parent.mkdir(parents=True)
    shard.write_bytes(b"PAR1 cut short")
    with pytest.raises(HbcError, match=r"damaged Parquet file .*shard-0.parquet.*rm .* && snakemake --cores 2"):
        StudyPlan(tiny())


def test_the_plan_of_the_tiny_study():
    config = tiny()
    plan = StudyPlan(config)
    shards = shard_plan(config)
    assert plan.shard_files("trials") == [f"results/trials/condition={s['condition']}/shard-{s['shard']}.parquet"
                                          for s in shards]
    w = SimpleNamespace(condition="injured", shard="0")
    assert plan.shard_seeds(w) == shards[2]["seeds"] == [s for s in shards if s["condition"] == "healthy"][0]["seeds"]
    assert plan.condition_changes(w) == '{"muscle_force_scale": {"rectus_femoris.left": 0.3}}'
    assert plan.exo_gains_input(SimpleNamespace(condition="exo_on")) == {"gains": "results/exo/best_gains.json"}
    assert plan.exo_gains_input(w) == {}
    assert plan.reference == "healthy" and plan.injured == ["injured"] and "exo_off" not in plan.quiet
    assert plan.push_test_conditions() == ["exo_off", "exo_on"]
    assert set(plan.claims_inputs()) == {"trials", "frames", "muscles", "baselines", "glutei"}
    # the muscle figures read each shard's muscle_means table and the trials, not the frames
    assert plan.muscle_records() == {"trials": plan.shard_files("trials"), "muscles": plan.shard_files("muscles")}
    assert plan.muscle_means_mem_mb(w, 1) == resources.muscle_means_memory_mb("myofullbody", config["duration"])
    # every render pick's query is a file of workflow/sql, and the rule reads it
    assert set(plan.render_picks) == {"fall", "injured", "exo"}
    assert all((ROOT / p["sql"]).is_file() for p in plan.render_picks.values())
    assert plan.render_sql() == sorted({p["sql"] for p in plan.render_picks.values()})
    # cluster requests are hbc/study/job_resources.py's, doubled on a second attempt
    cfg = plan.planner_config("injured")
    assert plan.shard_runtime(w, 1) == resources.runtime_minutes("myofullbody", cfg, config["duration"])
    assert plan.shard_mem_mb(w, 2) == 2 * resources.memory_mb("myofullbody", config["duration"])
    assert plan.baseline_runtime(SimpleNamespace(controller="posture"), 1) == resources.BASELINE_MINUTES
    assert plan.sac_runtime(None, 1) == resources.sac_runtime_minutes(60)
    sac = plan.baseline_mem_mb(SimpleNamespace(controller="sac"), 1)
    assert sac == plan.baseline_mem_mb(SimpleNamespace(controller="passive"), 1) + resources.TORCH_MEM_MB


def test_reordered_keys_give_the_same_params():
    a = StudyPlan(tiny("settings: {planner: {particles: 4, top_k: 2}}"))
    b = StudyPlan(tiny("settings: {planner: {top_k: 2, particles: 4}}"))
    w = SimpleNamespace(condition="healthy", shard="0")
    assert a.shard_settings(w) == b.shard_settings(w) and a.exo_tuning_params() == b.exo_tuning_params()


def test_a_condition_may_run_for_its_own_duration():
    import json

    plan = StudyPlan(tiny("push_curve: {levels: [{force: 9, duration: 0.01}, {force: 99, duration: 0.01}], "
                          "trials: 2, time: 0.05, duration: 0.08}"))
    curve, healthy = SimpleNamespace(condition="curve_off_random_1", shard="1"), SimpleNamespace(condition="healthy",
                                                                                                shard="0")
    assert plan.shard_duration(curve) == 0.08 and plan.shard_duration(healthy) == 0.06  # the study's
    assert plan.shard_sim_seconds(curve) == pytest.approx(0.08)  # one trial a shard
    assert plan.study_sim_seconds() == pytest.approx(0.06 * 5 + 0.08 * 4)  # tiny's 5 trials, 4 of the curve
    assert "duration" not in json.loads(plan.condition_changes(curve))  # a param of its own, not a model change


def test_a_push_curve_section_plans_its_conditions_on_one_seed_key():
    import json

    config = read_yaml(ROOT / "config/tiny_curve.yaml", "study config")
    validate(config, SCHEMA)
    plan = StudyPlan(config)
    names = ["curve_off_forward_0", "curve_off_forward_1", "curve_off_left_0", "curve_off_left_1"]
    assert [c for c in plan.conditions if c.startswith("curve_")] == names
    assert plan.push_curve_files() == [f"results/trials/condition={c}/shard-0.parquet" for c in names]
    seeds = {c: plan.shard_seeds(SimpleNamespace(condition=c, shard="0")) for c in names}
    assert len({tuple(s) for s in seeds.values()}) == 1  # every level and direction: the same seeds
    levels = json.loads(plan.push_curve_levels())
    assert [r["impulse"] for r in levels] == pytest.approx([1.0, 150.0, 1.0, 150.0])
    assert "curve_off_left_0" not in plan.quiet  # pushed conditions stay out of quiet standing
