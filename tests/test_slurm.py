"""The tiny study through `snakemake --executor slurm` with cluster/slurm, on a one-node
SLURM cluster started here, gives the same records as the local run."""

import json
import re
import subprocess

import pytest

from slurm_cluster import Cluster, why_not
from workflow_util import SNAKEMAKE, assert_same_records, copy_workflow

# test-cluster settings on top of the profile: no accounting (poll with squeue), no
# account, and a first status check after 5 s instead of 40
TEST_CLUSTER_ARGS = ["--slurm-status-command", "squeue", "--slurm-no-account",
                     "--slurm-init-seconds-before-status-checks", "5"]


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    reason = why_not()
    if reason:
        pytest.skip(f"no test SLURM cluster: {reason}")
    cluster = Cluster(tmp_path_factory.mktemp("slurm-state"))
    try:
        cluster.start()
        yield cluster
    finally:
        cluster.stop()


def test_tiny_study_on_slurm_equals_the_local_run(slurm, study, tmp_path):
    wd = copy_workflow(tmp_path / "wf")
    r = subprocess.run([*SNAKEMAKE, "--workflow-profile", "cluster/slurm", "--config", "study=config/tiny.yaml",
                        *TEST_CLUSTER_ARGS], cwd=wd, capture_output=True, text=True, timeout=900)
    log = r.stdout + r.stderr
    assert r.returncode == 0, log[-4000:]
    # every job went through SLURM: 5 shards (each with its muscle_means table, the group
    # shard), the tuning, DynSyn's groups, SAC's and DynSyn's training, 5 baseline evaluations
    # and one job for the analysis group
    submitted = re.findall(r"has been submitted with SLURM jobid (\d+)", log)
    assert len(submitted) == 15, log[-4000:]
    assert len(re.findall(r"Group job analysis", log)) == 1
    assert len(re.findall(r"Group job shard", log)) == 5
    jobs = subprocess.run(["squeue", "-h", "--states=all", "-o", "%i %T"], capture_output=True, text=True).stdout
    states = dict(line.split() for line in jobs.splitlines())
    assert all(states.get(j) == "COMPLETED" for j in submitted), jobs

    local = sorted((study / "results").glob("*/condition=*/shard-*.parquet"))
    assert len(local) == 15  # trials, frames and muscle means of 5 shards
    for f in local:
        assert_same_records(f, wd / f.relative_to(study))
    assert_same_records(study / "results/exo/bo_history.parquet", wd / "results/exo/bo_history.parquet")
    assert json.loads((wd / "results/exo/best_gains.json").read_text()) == json.loads(
        (study / "results/exo/best_gains.json").read_text())
    for fig in ("balance_region", "push_success", "exo_bo"):
        assert (wd / f"results/figures/{fig}.png").stat().st_size > 5000
