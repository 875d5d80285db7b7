from hbc.cli import main


def test_bench_prints_the_side_by_side_rates(capsys):
    args = ["bench", "--duration", "0.05", "--set", "planner.particles=2", "--set", "planner.top_k=1",
            "--set", "planner.horizon=0.02", "--set", "planner.execution=0.01"]
    assert main(args) == 0
    out = capsys.readouterr().out
    for label in ("raw batched stepping", "rollouts (ctrl + cost)", "ratio", "sim s per CPU-core-s", "peak resident memory"):
        assert label in out
