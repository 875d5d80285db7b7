import numpy as np
import pytest

from hbc.core.errors import ConfigError
from hbc.tuning import bayesian

BOUNDS = {"a": (0.0, 10.0), "b": (-1.0, 1.0)}
OPTIMUM = {"a": 3.0, "b": 0.4}


def quadratic(p):
    return -(((p["a"] - OPTIMUM["a"]) / 10) ** 2 + ((p["b"] - OPTIMUM["b"]) / 2) ** 2)


def batched(points):
    return [quadratic(p) for p in points]


def test_finds_the_optimum_of_a_known_function(tmp_path):
    rows = bayesian.optimise(batched, BOUNDS, iterations=16, initial=4, history=tmp_path / "h.parquet", seed=1)
    assert [r["phase"] for r in rows] == ["initial"] * 4 + ["ei"] * 12
    found = bayesian.best(rows, list(BOUNDS))
    assert abs(found["a"] - OPTIMUM["a"]) < 0.5 and abs(found["b"] - OPTIMUM["b"]) < 0.1
    best = [r["best_so_far"] for r in rows]
    assert best == sorted(best) and best[-1] > best[3]  # EI improved on the initial points
    assert best[-1] > -5e-3


class Stop(Exception):
    pass


def test_resumes_from_a_half_written_history(tmp_path):
    full = bayesian.optimise(batched, BOUNDS, iterations=8, initial=3, history=tmp_path / "full.parquet", seed=2)
    calls = []

    def interrupted(p):
        if len(calls) == 5:
            raise Stop
        calls.append(p)
        return quadratic(p)

    path = tmp_path / "h.parquet"
    with pytest.raises(Stop):
        bayesian.optimise(lambda ps: [interrupted(p) for p in ps], BOUNDS, iterations=8, initial=3, history=path, seed=2)
    assert len(bayesian.read_history(path, list(BOUNDS))) == 5  # every finished step was kept
    resumed_calls = []
    rows = bayesian.optimise(lambda ps: [resumed_calls.append(p) or quadratic(p) for p in ps], BOUNDS, iterations=8, initial=3,
                       history=path, seed=2)
    assert len(resumed_calls) == 3  # only the missing steps ran
    for a, b in zip(rows, full):
        assert [a[k] for k in ("a", "b", "objective")] == pytest.approx([b[k] for k in ("a", "b", "objective")],
                                                                        rel=1e-6, abs=1e-9)


def test_bad_bounds():
    with pytest.raises(ConfigError, match="upper bound"):
        bayesian.optimise(batched, {"a": (1.0, 1.0)}, 3, 1, "unused.parquet")


def test_history_must_match_the_parameters(tmp_path):
    path = tmp_path / "h.parquet"
    bayesian.optimise(batched, BOUNDS, iterations=2, initial=2, history=path)
    with pytest.raises(ConfigError, match="no column c"):
        bayesian.optimise(batched, {**BOUNDS, "c": (0, 1)}, 3, 2, path)
    assert np.isfinite(bayesian.read_history(path, list(BOUNDS))[0]["objective"])


def test_reference_points_come_first_and_count_as_evaluations(tmp_path):
    reference = {"a": 0.0, "b": 1.0}
    rows = bayesian.optimise(batched, BOUNDS, iterations=6, initial=2, history=tmp_path / "h.parquet", seed=1,
                       given=[reference])
    assert [r["phase"] for r in rows] == ["given", "initial", "initial", "ei", "ei", "ei"]
    assert {k: rows[0][k] for k in BOUNDS} == reference
    assert rows[0]["objective"] == pytest.approx(quadratic(reference))
    # the quasi-random points are those of a run without the reference
    plain = bayesian.optimise(batched, BOUNDS, iterations=2, initial=2, history=tmp_path / "p.parquet", seed=1)
    assert [[r[k] for k in BOUNDS] for r in rows[1:3]] == [[r[k] for k in BOUNDS] for r in plain]
    assert rows[-1]["best_so_far"] > rows[0]["objective"]


@pytest.mark.parametrize("point, message", [({"a": 0.0}, "exactly a, b"), ({"a": 11.0, "b": 0.0}, "outside")])
def test_bad_reference_points(tmp_path, point, message):
    with pytest.raises(ConfigError, match=message):
        bayesian.optimise(batched, BOUNDS, 4, 2, tmp_path / "h.parquet", given=[point])


def test_reference_points_leave_room_for_the_initial_ones(tmp_path):
    with pytest.raises(ConfigError, match="1 reference point"):
        bayesian.optimise(batched, BOUNDS, 2, 2, tmp_path / "h.parquet", given=[{"a": 0.0, "b": 0.0}])


def test_a_batch_of_candidates_is_proposed_and_evaluated_together(tmp_path):
    calls = []

    def objective(points):
        calls.append(len(points))
        return batched(points)

    rows = bayesian.optimise(objective, BOUNDS, iterations=13, initial=4, history=tmp_path / "h.parquet", seed=1, batch=3)
    # the initial points in one batch of 3 and one of 1, then qLogNEI steps of 3 (the last of 3)
    assert calls == [3, 1, 3, 3, 3] and len(rows) == 13
    assert [r["iteration"] for r in rows] == list(range(13))
    found = bayesian.best(rows, list(BOUNDS))
    assert abs(found["a"] - OPTIMUM["a"]) < 1.0 and abs(found["b"] - OPTIMUM["b"]) < 0.25
    batch = [(r["a"], r["b"]) for r in rows[4:7]]
    assert len(set(batch)) == 3  # a batch's points are distinct
    with pytest.raises(ConfigError, match="batch=0"):
        bayesian.optimise(objective, BOUNDS, 3, 1, tmp_path / "x.parquet", batch=0)
