"""The helpers the trial benchmarks share (benchmarks/rows.py) and learning_curve.py's names."""

import csv
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

from learning_curve import agent_and_decisions  # noqa: E402
from rows import append_rows, seed_list  # noqa: E402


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


def test_a_policy_file_names_its_agent_and_budget():
    assert agent_and_decisions(Path("run/snapshots/dynsyn_0100000.zip")) == ("dynsyn", 100000)
    assert agent_and_decisions(Path("run/sac.checkpoint")) == ("sac", None)
    with pytest.raises(ValueError, match="not a policy snapshot"):
        agent_and_decisions(Path("run/ppo_0001000.zip"))


@pytest.mark.parametrize("flag, value, named", [("--alive-bonus", "-5", "alive_bonus"), ("--seed", "-1", "seed"),
                                                ("--episode-end", "never", "episode_end"),
                                                ("--train-freq", "0", "train_freq"),
                                                ("--net-arch", "0", "net_arch"),
                                                ("--learning-rate-schedule", "cosine", "learning_rate_schedule")])
def test_learned_baselines_refuses_bad_settings_before_training(tmp_path, flag, value, named):
    import subprocess

    out = tmp_path / "run" / "learned.csv"
    script = Path(__file__).resolve().parents[1] / "benchmarks" / "learned_baselines.py"
    done = subprocess.run([sys.executable, str(script), flag, value, "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 2 and named in done.stderr.strip().splitlines()[-1]
    assert not out.parent.exists()
