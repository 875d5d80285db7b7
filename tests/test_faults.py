"""Faults: a writer or a trial job killed with SIGKILL leaves no partial output, and the
rerun completes the job; a failed job names its shard and its log."""

import signal
import subprocess
import sys
import time

import psutil
import pyarrow.parquet as pq
import yaml

from workflow_util import SNAKEMAKE, copy_workflow

SLOW_WRITER = """
import sys, time
from pathlib import Path
from hbc.records.tables import atomic_write
def write(tmp):
    with open(tmp, "wb") as fh:
        fh.write(b"half a file")
        fh.flush()
        print("writing", flush=True)
        time.sleep(60)
atomic_write(sys.argv[1], write)
"""


def test_a_writer_killed_midway_leaves_no_file_and_the_next_write_clears_its_leftover(tmp_path):
    target = tmp_path / "shard-0.parquet"
    p = subprocess.Popen([sys.executable, "-c", SLOW_WRITER, str(target)], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "writing"
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=30)
    assert not target.exists()
    leftover = list(tmp_path.iterdir())
    assert len(leftover) == 1 and leftover[0].name.startswith(".shard-0.parquet.")
    from hbc.records.tables import atomic_write

    atomic_write(target, lambda tmp: open(tmp, "w").write("whole"))
    assert [f.name for f in tmp_path.iterdir()] == ["shard-0.parquet"] and target.read_text() == "whole"


def _job_of(proc: psutil.Process, script: str) -> psutil.Process | None:
    for child in proc.children(recursive=True):
        try:
            if any(script in part for part in child.cmdline()):
                return child
        except psutil.NoSuchProcess:
            pass
    return None


def test_a_shard_job_killed_midway_leaves_no_shard_and_the_rerun_completes_it(tmp_path):
    wd = copy_workflow(tmp_path / "wf")
    cfg = yaml.safe_load((wd / "config/tiny.yaml").read_text())
    cfg.update(duration=0.4, conditions={"healthy": {"trials": 1}})
    del cfg["exoskeleton"]
    (wd / "config/kill.yaml").write_text(yaml.safe_dump(cfg))
    shard = "results/trials/condition=healthy/shard-0.parquet"
    log = wd / "results/logs/simulate_shard/healthy/shard-0.log"
    cmd = [*SNAKEMAKE, "--config", "study=config/kill.yaml", "--cores", "1", shard]

    run = subprocess.Popen(cmd, cwd=wd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + 120
    job = None
    while time.monotonic() < deadline:  # wait until the trial is stepping
        if log.exists() and "sim " in log.read_text():
            job = _job_of(psutil.Process(run.pid), "simulate_shard")
            if job:
                break
        time.sleep(0.2)
    assert job is not None, "the shard job never started its trial"
    job.send_signal(signal.SIGKILL)
    out, _ = run.communicate(timeout=120)
    assert run.returncode != 0
    assert "Error in rule simulate_shard" in out
    assert shard in out and "results/logs/simulate_shard/healthy/shard-0.log" in out  # names shard and log
    for kind in ("trials", "frames"):
        folder = wd / f"results/{kind}/condition=healthy"
        assert not folder.exists() or list(folder.iterdir()) == [], list(folder.iterdir())

    rerun = subprocess.run(cmd, cwd=wd, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stdout[-3000:] + rerun.stderr[-3000:]
    rows = pq.read_table(wd / shard).to_pylist()
    assert len(rows) == 1 and rows[0]["duration"] == 0.4
    assert pq.read_table(wd / "results/frames/condition=healthy/shard-0.parquet").num_rows == 201
