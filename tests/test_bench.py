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


def test_bench_measures_one_contact_against_another_side_by_side(capsys, tmp_path, monkeypatch):
    import tempfile

    import hbc.bench
    written = []
    real = hbc.bench.contact_variant
    monkeypatch.setattr(hbc.bench, "contact_variant", lambda *a: written.append(real(*a)) or written[-1])
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # the profile copies go in a folder removed after the run
    fast = ["--duration", "0.05", "--set", "planner.particles=2", "--set", "planner.top_k=1",
            "--set", "planner.horizon=0.02", "--set", "planner.execution=0.01"]
    assert main(["bench", *fast, "--contact", "cone=elliptic", "--contact", "impratio=100",
                 "--contact", "feet_condim=4", "--against-contact", "none"]) == 0
    out = capsys.readouterr().out
    against, these = out.split("these settings: ")
    assert "against (contact none): model" in against and "contact                  pyramidal cone, impratio 1," in against
    assert "contact                  elliptic cone, impratio 100," in these and "4" in these.split("condim ")[1].splitlines()[0]
    assert "speed-up" in these
    assert len(written) == 2 and all(tmp_path in p.parents for p in written)
    assert list(tmp_path.iterdir()) == []


def test_bench_with_a_bad_contact_fails_before_any_compute(capsys):
    assert main(["bench", "--against-contact", "cone=round"]) == 2
    err = capsys.readouterr().err
    assert "contact.cone" in err and len(err.strip().splitlines()) == 1
