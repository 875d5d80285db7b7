"""How long Snakemake takes to build the DAG and dry-run a study, and how many jobs it has.

    python benchmarks/dag_scale.py [--study config/paper.yaml] [--model-path MJCF]

Dry-runs the study with the local executor and with cluster/slurm (where the analysis
rules are one group job), each twice, and prints wall seconds, job counts and the ratio to
the default study's dry run measured in the same run. Target: the paper config under 60 s.
"""

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MS_HUMAN = ROOT.parent / "shared/models/ms-human-700/mj_fullbody_simple.xml"


def dry_run(study: str, extra: list[str], values: list[str] = ()) -> tuple[float, dict[str, int], str]:
    cmd = [sys.executable, "-m", "snakemake", "-n", *extra, "--config", f"study={study}", *values]
    start = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if r.returncode != 0:
        sys.exit(f"dry run failed: {' '.join(cmd)}\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    counts = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", r.stdout + r.stderr, re.M)}
    return wall, counts, r.stdout + r.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", default="config/paper.yaml")
    ap.add_argument("--model-path", default=os.environ.get("HBC_MS_HUMAN_700", str(MS_HUMAN)))
    a = ap.parse_args()
    study_args = [f"model_path={a.model_path}"] if "paper" in a.study else []
    print(f"study {a.study}; {os.cpu_count()} cores")
    base_wall, base_counts, _ = min(dry_run("config/config.yaml", ["--cores", "2"]) for _ in range(2))
    print(f"default study, local: {base_wall:6.2f} s, {base_counts.get('total')} jobs")
    for label, extra in (("local", ["--cores", "16"]), ("slurm", ["--workflow-profile", "cluster/slurm"])):
        runs = [dry_run(a.study, extra, study_args) for _ in range(2)]
        wall, counts, out = min(runs, key=lambda r: r[0])
        groups = len(re.findall(r"Group job", out))
        submitted = counts.get("total", 0) - counts.get("all", 0) - sum(
            counts.get(r, 0) for r in ("events", "com_trajectories", "balance_region", "contact_sites", "rectus_femoris",
                                       "emg", "database", "exo_bo_figure", "push_test")) * (groups > 0) + groups
        print(f"{a.study}, {label}: {wall:6.2f} s (ratio to the default study {wall / base_wall:.2f}), "
              f"{counts.get('total')} jobs, simulate_shard {counts.get('simulate_shard')}, "
              + (f"{submitted} cluster jobs with {groups} analysis group job" if groups else "no groups"))


if __name__ == "__main__":
    main()
