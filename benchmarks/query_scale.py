"""The workflow's aggregations at the paper's scale, on a dataset made of a real study's shards.

python benchmarks/query_scale.py --source . --out /path/with/space --trials 4500 [--study config/config.yaml]

1. Build (skipped when --out already holds it): every shard of the source study (its
   `results/trials` and `results/frames`, which `snakemake --cores 2` wrote) is replicated
   under new trial ids (copy k's seeds offset by k × 2**32, so healthy and injured replicas
   stay paired by seed) until the conditions hold about --trials trials, laid out
   as the study config `<out>/config/scale.yaml` plans its shards. Frames are written as the
   pipeline writes them (hbc/records/tables.py), all columns. The workflow (Snakefile, rules,
   scripts, SQL) is this checkout's, so a change to it is measured on the same data.
2. Time, one after another: the page-checksum check of every shard (once per file version,
   hbc/records/tables.py); the per-trial muscle means of every shard (rule muscle_means, one job per
   shard, --jobs processes; done once per shard, as Snakemake would); what every `hbc query`
   adds before it reads (each shard file against the dataset's study plan, hbc/records/manifest.py,
   and the marks of the files already checked whole); then each analysis rule
   of the workflow as Snakemake runs it (`snakemake <rule> --forcerun <rule> --allowed-rules
   <rule>`: that job alone, on the replicated shards), and `hbc query` over the views. A rule's
   time and peak memory are its job's, from the rule's `benchmark:` file (what the workflow
   spends on it); beside them, the whole `snakemake` command's wall time, which adds
   Snakemake's start and the parsing of the Snakefile and plan (paid once per command, not
   per job). `--by-hand` times `python workflow/scripts/<rule>.py study=config/scale.yaml`
   instead, which pays that parsing in every run.
Target on a 2-core machine: each under 10 s, peak memory under 4 GB. Rules the source study
has no data for (the push test without an exoskeleton) are reported as not run.
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from rows import write_rows

REPOSITORY = Path(__file__).resolve().parents[1]
RULES = ["events", "posturography", "stabilogram", "contact_sites", "balance_region", "com_trajectories",
         "rectus_femoris", "emg", "push_test", "database", "claims"]
QUERIES = {
    "events by condition": "SELECT condition, count(*) n, avg(standing_time) FROM events GROUP BY ALL",
    "mean CoM height of standing frames": "SELECT t.condition, avg(f.com_z) FROM frames f JOIN trials t "
                                          "USING (trial_id) WHERE t.outcome IN ('quiet', 'stood') GROUP BY ALL",
    "one muscle's mean force, frames": "SELECT t.condition, avg(f.muscle_force[100]) FROM frames f JOIN trials t "
                                       "USING (trial_id) GROUP BY ALL",
    "one muscle's mean force, muscle_means": "SELECT condition, avg(mean_force) FROM muscle_means "
                                             "WHERE muscle_index = 99 AND period = 'standing' GROUP BY ALL",
}


def replicate(job):
    """One output shard pair: copies of a source shard pair under new trial ids."""
    import pyarrow as pa
    import pyarrow.compute as pc

    from hbc.records import tables

    src_trials, src_frames, copies, out_trials, out_frames = job
    trials, frames = tables.read_table(src_trials), tables.read_table(src_frames)
    t_parts, f_parts = [], []
    for k in copies:
        # a trial id is model/condition/seed: the copy's seed is offset by k × 2**32
        new_id = {r["trial_id"]: f"{r['trial_id'].rsplit('/', 1)[0]}/{r['seed'] + k * 2**32}"
                  for r in trials.select(["trial_id", "seed"]).to_pylist()}

        def renamed(table):
            ids = pc.dictionary_encode(table["trial_id"]).combine_chunks()
            mapped = pa.array([new_id[x] for x in ids.dictionary.to_pylist()])
            column = pa.DictionaryArray.from_arrays(ids.indices, mapped).cast(pa.string())
            return table.set_column(table.schema.get_field_index("trial_id"), "trial_id", column)
        t = renamed(trials)
        t_parts.append(t.set_column(t.schema.get_field_index("seed"), "seed",
                                    pc.add(t["seed"], pa.scalar(k * 2**32, pa.int64()))))
        f_parts.append(renamed(frames))
    tables.atomic_writes([
        (out_frames, tables.parquet_writer(pa.concat_tables(f_parts).replace_schema_metadata(frames.schema.metadata))),
        (out_trials, tables.parquet_writer(pa.concat_tables(t_parts).replace_schema_metadata(trials.schema.metadata)))])
    return sum(len(f) for f in f_parts)


def muscle_means(job):
    """One shard's muscle_means table, as the rule writes it; its CPU seconds."""
    from hbc.records.muscle_means import shard_means
    from hbc.records.tables import write_parquet

    trials, frames, out, settle = job
    start = time.process_time()
    write_parquet(out, shard_means(trials, frames, settle))
    return time.process_time() - start


def build_muscle_means(out: Path, jobs: int) -> dict:
    from hbc.core.config import read_yaml

    settle = read_yaml(out / "config/scale.yaml", "study config").get("analysis", {}).get("settle_time", 0.5)
    work = [(t, out / "results/frames" / t.parent.name / t.name, out / "results/muscles" / t.parent.name / t.name,
             settle) for t in sorted((out / "results/trials").glob("condition=*/shard-*.parquet"))]
    work = [w for w in work if not w[2].exists()]
    start = time.perf_counter()
    with ProcessPoolExecutor(jobs) as pool:
        cpu = list(pool.map(muscle_means, work))
    return {"shards": len(work), "wall_s": time.perf_counter() - start, "cpu_s": sum(cpu),
            "cpu_s_per_shard": sum(cpu) / len(cpu) if cpu else 0.0}


def build(source: Path, out: Path, target_trials: int, jobs: int, study_file: str) -> dict:
    import yaml

    from hbc.core.config import read_yaml

    study = read_yaml(source / study_file, "study config")
    shards = sorted((source / "results/trials").glob("condition=*/shard-*.parquet"))
    n_source = sum(int(s["trials"]) for s in study["conditions"].values())
    copies = max(1, math.ceil(target_trials / n_source))
    per = int(study["trials_per_shard"])
    # each output shard holds `group` copies of one source shard: whole shards, fewer files
    group = max(1, min(copies, 10))
    work, conditions = [], {}
    for shard in shards:
        cond = shard.parent.name.split("=", 1)[1]
        k = int(shard.stem.split("-")[1])
        frames = source / "results/frames" / shard.parent.name / shard.name
        n_cond = study["conditions"][cond]["trials"]
        n_shards = math.ceil(n_cond / per)
        for g in range(0, copies, group):
            index = (g // group) * n_shards + k
            name = f"condition={cond}/shard-{index}.parquet"
            work.append((shard, frames, list(range(g, min(copies, g + group))), out / "results/trials" / name,
                         out / "results/frames" / name))
        conditions[cond] = n_shards * math.ceil(copies / group)
    spec = json.loads(json.dumps(study))
    for cond, n in conditions.items():  # the plan of shards: trials_per_shard × shards, one shard per file
        spec["conditions"][cond]["trials"] = n * per * group
    spec["trials_per_shard"] = per * group
    out.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "workflow", "config", "data", "envs"):  # the workflow being measured: this checkout's
        if (REPOSITORY / name).is_dir():
            shutil.copytree(REPOSITORY / name, out / name, dirs_exist_ok=True)
        else:
            shutil.copy(REPOSITORY / name, out / name)
    (out / "config/scale.yaml").write_text(yaml.safe_dump(spec, sort_keys=False))
    for extra in ("baselines", "exo"):
        if (source / "results" / extra).exists():
            shutil.copytree(source / "results" / extra, out / "results" / extra, dirs_exist_ok=True)
    start = time.perf_counter()
    with ProcessPoolExecutor(jobs) as pool:
        frames = sum(pool.map(replicate, work))
    return {"copies": copies, "trials": copies * n_source, "frames": frames, "files": len(work),
            "build_s": time.perf_counter() - start}


def write_plan(out: Path) -> int:
    """The replicated dataset's study plan (hbc/records/manifest.py): every shard file with the key it
    carries. Its shards were copied, not simulated, so the plan is the dataset as built."""
    from hbc.records.manifest import PLAN_FILE
    from hbc.records.manifest import write_plan as write
    from hbc.records.tables import file_metadata

    results = out / "results"
    files = {}
    for kind in ("trials", "frames", "muscles"):
        for path in sorted((results / kind).glob("condition=*/shard-*.parquet")):
            key = file_metadata(path).get("shard_key")
            files[str(path.relative_to(results))] = {"shard_key": key} if key else {}
    write(results / PLAN_FILE, files, "python benchmarks/query_scale.py")
    return len(files)


def timed(cmd, cwd) -> dict:
    """Wall time and peak resident memory of one command (GNU time's %M)."""
    r = subprocess.run(["/usr/bin/time", "-f", "hbc-time %e %M", *cmd], cwd=cwd, capture_output=True, text=True)
    line = [x for x in r.stderr.splitlines() if x.startswith("hbc-time ")][-1].split()
    errors = [x for x in r.stderr.splitlines() if x.startswith("hbc: error") or "Error" in x]
    return {"wall_s": float(line[1]), "peak_mb": int(line[2]) / 1024, "rc": r.returncode,
            "error": errors[-1] if r.returncode and errors else ""}


def timed_rule(rule: str, out: Path, by_hand: bool) -> dict:
    """One analysis rule's job on the replicated study: its own time and peak memory (the
    rule's benchmark file), and the wall time of the command that ran it."""
    if by_hand:
        return timed([sys.executable, f"workflow/scripts/{rule}.py", "study=config/scale.yaml"], out)
    snakemake = Path(sys.executable).with_name("snakemake")
    bench = out / "results/benchmarks" / f"{rule}.tsv"
    bench.unlink(missing_ok=True)
    # only this rule may run: the replicated shards have no Snakemake provenance, and code
    # changes since they were written must not rerun (or delete) them
    r = timed([str(snakemake), rule, "--cores", "2", "--forcerun", rule, "--allowed-rules", rule,
               "--rerun-triggers", "mtime", "--config", "study=config/scale.yaml"], out)
    if r["rc"] or not bench.exists():
        return {**r, "command_wall_s": r["wall_s"], "wall_s": float("nan")}
    with open(bench) as fh:
        job = next(csv.DictReader(fh, delimiter="\t"))
    peak = float(job["max_rss"]) if job["max_rss"] not in ("", "NA") else float("nan")  # NA: too short to sample
    return {"wall_s": float(job["s"]), "peak_mb": peak, "rc": 0, "error": "",
            "command_wall_s": r["wall_s"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", default=".", help="a study folder whose results/ a full run wrote")
    ap.add_argument("--out", required=True, help="where the replicated study goes (about 30 GB at 4,500 trials)")
    ap.add_argument("--trials", type=int, default=4500)
    ap.add_argument("--study", default="config/config.yaml", help="the source study's config, relative to --source")
    ap.add_argument("--jobs", type=int, default=os.cpu_count())
    ap.add_argument("--csv", default="results/query_scale.csv")
    ap.add_argument("--by-hand", action="store_true", help="time each rule's script run by hand, not its Snakemake job")
    a = ap.parse_args()
    source, out = Path(a.source).resolve(), Path(a.out).resolve()
    if not (out / "config/scale.yaml").exists():
        print(json.dumps(build(source, out, a.trials, a.jobs, a.study)), flush=True)
    size = sum(f.stat().st_size for f in (out / "results/frames").rglob("*.parquet"))
    print(f"frames on disk: {size / 1e9:.1f} GB", flush=True)
    rows = []
    py = sys.executable
    # every shard's pages checked once (database.connect remembers it per file version)
    check = ("import glob; from hbc.records import database; "
             "database.connect(sorted(glob.glob('results/trials/**/*.parquet', recursive=True)), "
             "sorted(glob.glob('results/frames/**/*.parquet', recursive=True)))")
    r = timed([py, "-c", check], out)
    rows.append({"what": "page checksums of every shard, once", **r})
    print(f"{rows[-1]['what']:40s} {r['wall_s']:7.1f} s  peak {r['peak_mb']:7.0f} MB  {r['error']}", flush=True)
    m = build_muscle_means(out, a.jobs)
    rows.append({"what": f"rule muscle_means, {m['shards']} shards on {a.jobs} processes", "wall_s": m["wall_s"],
                 "peak_mb": float("nan"), "rc": 0, "error": f"{m['cpu_s_per_shard']:.2f} CPU s a shard"})
    print(f"{rows[-1]['what']:40s} {m['wall_s']:7.1f} s  {rows[-1]['error']}", flush=True)
    files = write_plan(out)
    # what every `hbc query` adds: each shard file's footer against the plan, and the marks of
    # the files already checked whole (the first row read them)
    plan_check = ("from hbc.records import database; f = database.result_files('results'); "
                  "[database.verify(f.paths(k)) for k in ('trials', 'frames', 'muscles')]")
    r = timed([py, "-c", plan_check], out)
    rows.append({"what": f"study plan and marks of {files} shard files", **r})
    print(f"{rows[-1]['what']:40s} {r['wall_s']:7.1f} s  peak {r['peak_mb']:7.0f} MB  {r['error']}", flush=True)
    import yaml
    has_exo = bool(yaml.safe_load((out / "config/scale.yaml").read_text()).get("exoskeleton"))
    for rule in RULES:
        if rule == "push_test" and not has_exo:
            rows.append({"what": f"rule {rule}", "wall_s": float("nan"), "peak_mb": float("nan"), "rc": 0,
                         "error": "not run: the source study has no push test"})
            continue
        r = timed_rule(rule, out, a.by_hand)
        rows.append({"what": f"rule {rule}", **r})
        command = f"(command {r['command_wall_s']:.1f} s)" if "command_wall_s" in r else ""
        print(f"{rows[-1]['what']:40s} {r['wall_s']:7.1f} s  peak {r['peak_mb']:7.0f} MB  {command} {r['error']}",
              flush=True)
    for name, sql in QUERIES.items():
        r = timed([py, "-m", "hbc", "query", sql, "--results", "results"], out)
        rows.append({"what": f"hbc query: {name}", **r})
        print(f"{rows[-1]['what']:40s} {r['wall_s']:7.1f} s  peak {r['peak_mb']:7.0f} MB  {r['error']}", flush=True)
    Path(a.csv).parent.mkdir(parents=True, exist_ok=True)
    write_rows(a.csv, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
