"""The helpers the trial benchmarks share (benchmarks/rows.py), learning_curve.py's names and
learning_curve_stats.py's and training_seed_stats.py's pairing."""

import csv
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

from learning_curve import agent_and_decisions  # noqa: E402
from learning_curve_stats import comparisons  # noqa: E402
from rows import append_rows, read_rows, seed_list, variant_profile, write_rows  # noqa: E402
from training_seed_stats import (  # noqa: E402,E501
    between_seed_share,
    paired_over_seeds,
    policy_medians,
    reference_differences,
)


def test_seed_lists():
    assert seed_list("1-5,9") == [1, 2, 3, 4, 5, 9]
    assert seed_list("7") == [7]
    assert seed_list("3,1") == [3, 1]


def test_rows_are_appended_under_one_header(tmp_path, capsys):
    out = tmp_path / "rows.csv"
    with ThreadPoolExecutor(2) as pool:
        append_rows([pool.submit(dict, seed=s, outcome="stood") for s in (1, 2)], out, lambda r: f"seed {r['seed']}")
        append_rows([pool.submit(dict, seed=3, outcome="fell")], out, lambda r: "x")
    with open(out) as fh:
        rows = list(csv.DictReader(fh))
    assert sorted(r["seed"] for r in rows) == ["1", "2", "3"] and out.read_text().count("seed,outcome") == 1
    assert "[2/2," in capsys.readouterr().out


def test_rows_with_a_new_column_are_appended_to_an_older_file_as_one_table(tmp_path):
    out = tmp_path / "rows.csv"
    with ThreadPoolExecutor(1) as pool:
        append_rows([pool.submit(dict, seed=1, outcome="stood")], out, lambda r: "x")
        append_rows([pool.submit(dict, seed=2, outcome="fell", machine="cpu A")], out, lambda r: "x")
        append_rows([pool.submit(dict, seed=3, outcome="stood")], out, lambda r: "x")
    rows = read_rows(out)
    assert [(r["seed"], r["outcome"], r["machine"]) for r in rows] == [("1", "stood", ""), ("2", "fell", "cpu A"),
                                                                        ("3", "stood", "")]
    assert out.read_text().count("seed,outcome") == 1


def test_rows_are_written_whole_with_every_column(tmp_path):
    out = tmp_path / "rows.csv"
    write_rows(out, [{"seed": 1, "outcome": "stood"}, {"seed": 2, "outcome": "fell", "error": "diverged"}])
    assert out.read_text().splitlines()[0] == "seed,outcome,error"
    assert read_rows(out) == [{"seed": "1", "outcome": "stood", "error": ""},
                              {"seed": "2", "outcome": "fell", "error": "diverged"}]
    assert [p.name for p in tmp_path.iterdir()] == ["rows.csv"]  # no temporary file left beside it


def test_a_policy_file_names_its_agent_and_budget():
    assert agent_and_decisions(Path("run/snapshots/dynsyn_0100000.zip")) == ("dynsyn", 100000)
    assert agent_and_decisions(Path("run/sac.checkpoint")) == ("sac", None)
    with pytest.raises(ValueError, match="not a policy snapshot"):
        agent_and_decisions(Path("run/ppo_0001000.zip"))


def test_a_learning_curve_is_compared_by_seed_snapshot_to_snapshot_and_pooled():
    seeds = range(1, 9)
    passive = [{"agent": "passive", "seed": s, "standing_time": 0.5} for s in seeds]
    # snapshot 200 stands 0.1 s longer than 100 on every seed; 300 a further 0.2 s; the seed
    # 99 row has no passive partner and must not be paired
    curve = [{"agent": "sac", "decisions": b, "seed": s, "standing_time": 0.5 + 0.01 * s + extra}
             for b, extra in ((100, 0.0), (200, 0.1), (300, 0.3)) for s in seeds]
    curve += [{"agent": "sac", "decisions": 300, "seed": 99, "standing_time": 9.0}]
    rows = {(r["decisions"], r["compared"]): r for r in comparisons(curve, passive, ["passive"], pool_from=200)}
    step = rows[(200, "snapshot 100")]
    assert step["n"] == 8 and step["longer"] == 8 and step["effect"] == pytest.approx(0.1)
    assert step["p_value"] < 0.01 and step["ci_low"] == pytest.approx(0.1)
    assert rows[(300, "passive")]["n"] == 8 and rows[(300, "passive")]["effect"] == pytest.approx(0.045 + 0.3)
    pooled = rows[("pooled 200-300 (2 snapshots)", "passive")]
    assert pooled["n"] == 8 and pooled["effect"] == pytest.approx(0.045 + 0.2)
    assert (100, "snapshot 100") not in rows and ("pooled 100-300 (3 snapshots)", "passive") not in rows


def test_the_learning_curve_figure_draws_medians_references_and_resolved_differences():
    from hbc.analysis import figures

    seeds = range(1, 9)
    passive = [{"agent": "passive", "seed": s, "standing_time": 0.5} for s in seeds]
    # snapshot 100 falls 0.3 s before passive on every seed; snapshot 200 equals it on average
    curve = [{"agent": "sac", "decisions": 100, "seed": s, "standing_time": 0.2} for s in seeds]
    curve += [{"agent": "sac", "decisions": 200, "seed": s, "standing_time": 0.5 + (0.1 if s % 2 else -0.1)}
              for s in seeds]
    rows = comparisons(curve, passive, ["passive"], pool_from=None)
    fig = figures.learning_curve(curve, rows, {"passive": 0.5, "hbc": 10.0}, "passive")
    left, right = fig.axes
    medians = [line for line in left.get_lines() if line.get_label().startswith("sac")]
    assert list(medians[0].get_ydata()) == pytest.approx([0.2, 0.5])
    assert any(list(line.get_ydata()) == [0.5, 0.5] for line in left.get_lines())  # passive's median
    assert "hbc median 10 s" in left.get_title()  # 20 times the curve's top: named, not drawn
    filled, open_ = [line for line in right.get_lines() if line.get_marker() == "o"]
    assert list(filled.get_ydata()) == pytest.approx([-0.3]) and list(open_.get_ydata()) == pytest.approx([0.0])


def test_learning_curve_stats_refuses_a_figure_it_cannot_write(tmp_path):
    import subprocess

    rows = tmp_path / "rows.csv"
    rows.write_text("agent,decisions,seed,outcome,standing_time,policy\nsac,100,1,fell,0.2,sac_100.zip\n"
                    "passive,,1,fell,0.5,\n")
    script = Path(__file__).resolve().parents[1] / "benchmarks" / "learning_curve_stats.py"
    for figure in (tmp_path / "curve.svg", tmp_path / "missing" / "curve.png"):
        done = subprocess.run([sys.executable, str(script), str(rows), "--reference", str(rows), "--against", "passive",
                               "--figure", str(figure)], capture_output=True, text=True)
        assert done.returncode == 2 and "--figure" in done.stderr.strip().splitlines()[-1]
        assert not figure.exists()


def test_arms_are_compared_policy_by_policy_over_training_seeds():
    def arm(shift):  # 8 policies (training seeds) of 4 evaluation seeds; policy k stands 0.1 k s longer
        return [{"agent": "sac", "train_seed": k, "seed": s, "standing_time": 0.1 * k + 0.01 * s + shift(k)}
                for k in range(8) for s in range(4)]

    x, y = arm(lambda k: 0.0), arm(lambda k: 0.05 if k < 7 else -0.05)
    r = paired_over_seeds(policy_medians(y, "sac"), policy_medians(x, "sac"))
    assert r["n"] == 8 and r["longer"] == 7 and r["effect"] == pytest.approx((7 * 0.05 - 0.05) / 8)
    # exact: of the 256 sign patterns of seven +0.05 and one −0.05, 9 give a sum of 0.3 or more
    # (any one sign flipped, or none) and 9 one of −0.3 or less
    assert r["p_value"] == pytest.approx(18 / 256)
    # the policies differ by far more than their evaluation seeds do
    assert 0.95 < between_seed_share(x, "sac") < 1.0
    noise = [{"agent": "sac", "train_seed": k, "seed": s, "standing_time": 0.1 * (s % 2)} for k in range(8) for s in range(4)]
    assert between_seed_share(noise, "sac") == pytest.approx(-1 / 3)  # ICC(1)'s floor, −1 / (k − 1)
    d = reference_differences(x, "sac", {s: 0.01 * s + 0.2 for s in range(4)})
    assert d == pytest.approx({k: 0.1 * k - 0.2 for k in range(8)})


@pytest.mark.parametrize("flag, value, named", [("--alive-bonus", "-5", "alive_bonus"), ("--seed", "-1", "seed"),
                                                ("--episode-end", "never", "episode_end"),
                                                ("--train-freq", "0", "train_freq"),
                                                ("--net-arch", "0", "net_arch"),
                                                ("--learning-rate-schedule", "cosine", "learning_rate_schedule"),
                                                ("--train-seeds", "0-b", "--train-seeds 0-b")])
def test_learned_baselines_refuses_bad_settings_before_training(tmp_path, flag, value, named):
    import subprocess

    out = tmp_path / "run" / "learned.csv"
    script = Path(__file__).resolve().parents[1] / "benchmarks" / "learned_baselines.py"
    done = subprocess.run([sys.executable, str(script), flag, value, "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 2 and named in done.stderr.strip().splitlines()[-1]
    assert not out.parent.exists()


def test_compare_results_counts_nan_equal_to_nan_and_a_changed_value_as_changed(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq
    from compare_results import differences

    nan = float("nan")
    for folder, cop, force in (("a", [0.1, nan], [700.0, 0.0]), ("b", [0.1, nan], [700.0, 0.0]), ("c", [0.1, nan], [700.5, 0.0])):
        (tmp_path / folder).mkdir()
        pq.write_table(pa.table({"right_cop_x": cop, "right_fz": force, "wall_time": [1.0, 2.0] if folder == "a" else [3.0, 4.0]}),
                       tmp_path / folder / "shard-0.parquet")
    assert differences(tmp_path / "a", tmp_path / "b") == {"shard-0.parquet": (["wall_time"], [])}
    assert differences(tmp_path / "a", tmp_path / "c") == {"shard-0.parquet": (["right_fz", "wall_time"], [])}


def test_a_benchmark_runs_the_contact_it_is_given(tmp_path):
    import yaml

    from hbc.core.errors import HbcError

    assert variant_profile("myofullbody", None, (), tmp_path) is None  # the shipped profile as it is
    loaded = yaml.safe_load(open(variant_profile("myofullbody", None, ("none",), tmp_path)))
    assert "contact" not in loaded and loaded["name"] == "myofullbody"  # as the model file loads
    changed = yaml.safe_load(open(variant_profile("myofullbody", None, ("impratio=10",), tmp_path)))["contact"]
    assert changed == {"cone": "elliptic", "impratio": 10, "feet_condim": 4}  # the rest as the profile has it
    for bad, what in ((("none", "impratio=10"), "takes no other"), (("impratio=0.2",), "contact.impratio")):
        with pytest.raises(HbcError, match=what):
            variant_profile("myofullbody", None, bad, tmp_path)


def test_a_benchmark_holds_the_joints_it_is_told_to_hold(tmp_path):
    import yaml

    from hbc.core.errors import HbcError
    from hbc.model.profile import load_profile_file

    planned = load_profile_file("myofullbody")["planned_joints"]
    held = yaml.safe_load(open(variant_profile("myofullbody", None, ("impratio=10",), tmp_path,
                                               ("subtalar_angle_r", "subtalar_angle_l"))))
    assert list(held["planned_joints"]) == [j for j in planned if not j.startswith("subtalar")]
    assert held["contact"]["impratio"] == 10  # both changes in the one profile
    with pytest.raises(HbcError, match="--hold mtp_angle_r: not one of the profile's planned joints"):
        variant_profile("myofullbody", None, (), tmp_path, ("mtp_angle_r",))


def test_a_benchmark_plans_a_joint_at_the_spread_it_is_given(tmp_path):
    import yaml

    from hbc.core.errors import HbcError
    from hbc.model.profile import load_profile_file

    planned = load_profile_file("myofullbody")["planned_joints"]
    changed = yaml.safe_load(open(variant_profile("myofullbody", None, (), tmp_path, (),
                                                  ("subtalar_angle_r=0.01",))))["planned_joints"]
    assert changed == {**planned, "subtalar_angle_r": 0.01}  # the others, and their order, as shipped
    added = yaml.safe_load(open(variant_profile("myofullbody", None, (), tmp_path, (),
                                                ("hip_rotation_r=0.04",))))["planned_joints"]
    assert added == {**planned, "hip_rotation_r": 0.04} and list(added)[-1] == "hip_rotation_r"
    for hold, bad, what in (((), "subtalar_angle_r=0", "positive"), ((), "subtalar_angle_r=nan", "positive"),
                            (("subtalar_angle_r",), "subtalar_angle_r=0.01", "is held")):
        with pytest.raises(HbcError, match=what):
            variant_profile("myofullbody", None, (), tmp_path, hold, (bad,))


def test_an_arm_is_named_by_its_contact_settings_and_held_joints():
    from quiet_standing import arm_of

    assert arm_of({"contact": "", "settings": ""}) == "defaults"
    assert arm_of({"contact": "impratio=10", "settings": "cost.imitation=100"}) == "impratio=10 cost.imitation=100"
    held = {"contact": "", "settings": "cost.imitation=100", "held": "subtalar_angle_r subtalar_angle_l"}
    assert arm_of(held) == "cost.imitation=100 hold subtalar_angle_r subtalar_angle_l"  # not pooled with I
    assert arm_of({**held, "held": "", "spread": "subtalar_angle_r=0.01"}) == \
        "cost.imitation=100 spread subtalar_angle_r=0.01"


def test_standing_rate_refuses_a_spread_for_a_joint_the_model_lacks_before_any_trial(tmp_path):
    import subprocess

    out = tmp_path / "run" / "rates.csv"
    script = Path(__file__).resolve().parents[1] / "benchmarks" / "standing_rate.py"
    done = subprocess.run([sys.executable, str(script), "--spread", "no_such_joint=0.01", "--out", str(out)],
                          capture_output=True, text=True, cwd=script.parent)
    assert done.returncode == 2 and "no_such_joint" in done.stderr.strip().splitlines()[-1]
    assert not out.parent.exists()


def test_a_resumed_standing_rate_run_leaves_out_only_the_seeds_it_has_at_its_settings():
    from standing_rate import done_seeds

    def row(seed, settings="", held="", duration="60.0"):
        return {"model": "myofullbody", "seed": str(seed), "duration": duration, "settings": settings, "contact": "",
                "held": held}

    rows = [row(101), row(102, "cost.heading=100"), row(103, held="subtalar_angle_r"), row(104, duration="5.0"),
            row(105)]
    assert done_seeds(rows, "myofullbody", 60, "", "", "") == {101, 105}
    assert done_seeds(rows, "myofullbody", 60, "cost.heading=100", "", "") == {102}
    assert done_seeds(rows, "myofullbody", 60, "", "", "subtalar_angle_r") == {103}
    assert done_seeds(rows, "ms-human-700", 60, "", "", "") == set()
    rows.append({**row(106), "spread": "subtalar_angle_r=0.01"})
    assert done_seeds(rows, "myofullbody", 60, "", "", "", "subtalar_angle_r=0.01") == {106}
    assert 106 not in done_seeds(rows, "myofullbody", 60, "", "", "")
