from hbc.cli import main


def test_bench_prints_the_side_by_side_rates(capsys):
    args = ["bench", "--duration", "0.05", "--set", "planner.particles=2", "--set", "planner.top_k=1",
            "--set", "planner.horizon=0.02", "--set", "planner.execution=0.01"]
    assert main(args) == 0
    out = capsys.readouterr().out
    for label in ("raw batched stepping", "rollouts (ctrl + cost)", "ratio", "sim s per CPU-core-s", "peak resident memory"):
        assert label in out


def test_bench_against_measures_a_second_configuration_in_the_same_run(capsys):
    fast = ["--duration", "0.05", "--set", "planner.particles=2", "--set", "planner.top_k=1",
            "--set", "planner.horizon=0.02", "--set", "planner.execution=0.01"]
    assert main(["bench", *fast, "--against", "planner.rollout_arms=moving"]) == 0
    out = capsys.readouterr().out
    assert "against (planner.rollout_arms=moving): model" in out and "these settings: model" in out
    assert out.count("raw batched stepping") == 2
    speedup = [line for line in out.splitlines() if line.startswith("speed-up")]
    assert len(speedup) == 1 and "x sim s per CPU-core-s" in speedup[0]


def test_bench_against_with_a_bad_value_fails_before_any_compute(capsys):
    assert main(["bench", "--against", "planner.rollout_arms=floppy"]) == 2
    err = capsys.readouterr().err
    assert "planner.rollout_arms" in err and len(err.strip().splitlines()) == 1
