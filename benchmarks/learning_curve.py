"""What a learned baseline reaches at each budget on its way: the policy snapshots of one
training (train_sac's `snapshots`, named <agent>_<decisions>.zip) or its checkpoint
(<agent>.checkpoint, the training as it stands), each evaluated on the same seeded trials.

python benchmarks/learning_curve.py RUN/snapshots/*.zip RUN/sac.checkpoint --trials 20 --duration 60 --out curve.csv

The seeds are the default study's baseline seeds (hbc.study.design.trial_seed(base_seed, "baseline",
i)), as in learned_baselines.py, so the rows pair with its final policies' by seed. One row per
policy and seed, appended to --out as it finishes. With --training-curves DIR, each checkpoint's
training curve so far (one row per episode: its decisions, return and seconds) is written there
as <agent>_<decisions>_training.csv.
"""

import argparse
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from rows import append_rows


def agent_and_decisions(path: Path) -> tuple[str, int | None]:
    """'sac_0100000.zip' → ('sac', 100000); 'dynsyn.checkpoint' → ('dynsyn', None: read from it)."""
    agent, _, decisions = path.stem.partition("_")
    if agent not in ("sac", "dynsyn"):
        raise ValueError(f"{path}: not a policy snapshot or checkpoint of sac or dynsyn (its name says which)")
    return agent, int(decisions) if decisions.isdigit() else None


def one(path, agent, decisions, model, model_path, seed, duration, action_map):
    from hbc.baselines.sac_settings import SacSettings
    from hbc.study.baselines import evaluate

    with tempfile.TemporaryDirectory() as tmp:
        rows = evaluate(agent, model, model_path, [seed], duration, None, Path(tmp) / "trials.parquet", policy=path,
                        sac_settings=SacSettings(action_map=action_map))
    r = rows[0]
    return {"agent": agent, "decisions": decisions, "seed": seed, "outcome": r["outcome"],
            "standing_time": r["standing_time"], "policy": Path(path).name}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("policies", nargs="+", type=Path)
    ap.add_argument("--model", default="myofullbody")
    ap.add_argument("--model-path")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--base-seed", type=int, default=2026)
    ap.add_argument("--action-map", default="sigmoid",
                    help="for a checkpoint's policy, which does not record it (a snapshot does)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--training-curves", type=Path, help="a folder for the checkpoints' training curves so far")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.training_curves is not None and not a.training_curves.is_dir():
        ap.error(f"--training-curves {a.training_curves}: no such folder")
    from hbc.baselines.checkpoints import policy_from_checkpoint
    from hbc.study.design import trial_seed

    seeds = [trial_seed(a.base_seed, "baseline", i) for i in range(a.trials)]
    with tempfile.TemporaryDirectory() as tmp:
        jobs = []
        for path in a.policies:
            if not path.is_file():
                ap.error(f"{path}: no such file")
            try:
                agent, decisions = agent_and_decisions(path)
            except ValueError as e:
                ap.error(str(e))
            if path.suffix == ".checkpoint":
                written = Path(tmp) / f"{agent}.zip"
                curve = Path(tmp) / f"{agent}_training.csv"
                decisions = policy_from_checkpoint(path, written, curve if a.training_curves else None)
                path = written.rename(Path(tmp) / f"{agent}_{decisions:07d}.zip")
                if a.training_curves:
                    curve.replace(a.training_curves / f"{agent}_{decisions:07d}_training.csv")
            jobs.append((str(path), agent, decisions))
        with ProcessPoolExecutor(a.jobs) as pool:
            futures = [pool.submit(one, path, agent, decisions, a.model, a.model_path, seed, a.duration, a.action_map)
                       for path, agent, decisions in jobs for seed in seeds]
            append_rows(futures, a.out, lambda r: f"{r['agent']} at {r['decisions']} decisions, seed {r['seed']}: "
                                                  f"{r['outcome']} {r['standing_time']:.2f} s")


if __name__ == "__main__":
    sys.exit(main())
