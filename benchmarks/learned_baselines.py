"""SAC against DynSyn at one training budget: the same environment, reward, training seed and
budget, evaluated on the same seeded start states (standing time to a limit).

python benchmarks/learned_baselines.py --timesteps 4000 --trials 4 --duration 10 --out learned.csv

Trains each agent in its own process (--jobs 2 runs them side by side), then evaluates each
policy on the baseline seeds of the default study (hbc.study.design.trial_seed(base_seed,
"baseline", i)). One row per agent and seed; the training curves are written beside --out.
A training stopped part way goes on from its checkpoint (beside --out) when the same command
runs again, so a budget of hours can run in pieces. The policy on the way is kept every
--snapshot-every decisions (beside --out, in snapshots/), for benchmarks/learning_curve.py.
"""

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from rows import seed_list, write_rows


def train_and_evaluate(agent, model, model_path, sac_spec, dynsyn_spec, seeds, duration, out_dir, snapshot_every):
    from hbc.baselines.dynsyn import DynSynSettings, build_groups, read_groups
    from hbc.baselines.sac_settings import SacSettings
    from hbc.baselines.training import train_sac
    from hbc.study.baselines import evaluate
    from hbc.trial.setup import prepare

    setup = prepare(model, model_path=model_path)
    sac = SacSettings.from_spec(sac_spec)
    options, group_s = {}, 0.0
    if agent == "dynsyn":
        dynsyn = DynSynSettings.from_spec(dynsyn_spec)
        t = time.perf_counter()
        groups = out_dir / "dynsyn_groups.json"
        build_groups(setup, dynsyn, groups)
        group_s = time.perf_counter() - t
        options = {"groups": read_groups(groups, setup.model), "dynsyn": dynsyn}
    policy, curve = out_dir / f"{agent}_policy.zip", out_dir / f"{agent}_training.csv"
    with open(out_dir / f"{agent}_training.log", "a") as log:
        snapshots = out_dir / "snapshots"
        snapshots.mkdir(exist_ok=True)
        done = train_sac(setup, sac, policy, curve, log=log, checkpoint=out_dir / f"{agent}.checkpoint",
                         snapshots=snapshots, snapshot_every=snapshot_every, **options)
    rows = evaluate(agent, model, model_path, seeds, duration, None, out_dir / f"{agent}.parquet", policy=policy,
                    sac_settings=sac)
    return [{"agent": agent, "action_map": sac.action_map, "episode_end": sac.episode_end,
             "alive_bonus": sac.alive_bonus, "train_freq": sac.train_freq, "gradient_steps": sac.gradient_steps,
             "learning_rate": sac.learning_rate, "learning_rate_schedule": sac.learning_rate_schedule,
             "net_arch": "x".join(map(str, sac.net_arch)), "normalize_observations": sac.normalize_observations,
             "train_seed": sac.seed, "seed": r["seed"], "outcome": r["outcome"],
             "standing_time": r["standing_time"],
             "timesteps": sac.timesteps, "episodes": done["episodes"], "train_wall_s": round(done["wall_s"], 1),
             "groups_wall_s": round(group_s, 1)} for r in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="myofullbody")
    ap.add_argument("--model-path")
    ap.add_argument("--timesteps", type=int, default=4000)
    ap.add_argument("--learning-starts", type=int, default=1000)
    ap.add_argument("--episode-seconds", type=float, default=5.0)
    # without these, SacSettings' defaults
    ap.add_argument("--action-map", help="baselines.sac.action_map: linear or sigmoid")
    ap.add_argument("--episode-end", help="baselines.sac.episode_end: body_touch or unhealthy")
    ap.add_argument("--alive-bonus", type=float, help="baselines.sac.alive_bonus: reward a decision")
    ap.add_argument("--train-freq", type=int, help="baselines.sac.train_freq: decisions between updates")
    ap.add_argument("--gradient-steps", type=int, help="baselines.sac.gradient_steps: steps an update")
    ap.add_argument("--seed", type=int, help="baselines.sac.seed: the training seed")
    ap.add_argument("--train-seeds", help="several training seeds, e.g. 0-7: a policy of each agent for each, "
                    "trained in its own folder beside --out, all their rows in --out (instead of --seed)")
    ap.add_argument("--learning-rate", type=float, help="baselines.sac.learning_rate")
    ap.add_argument("--learning-rate-schedule", help="baselines.sac.learning_rate_schedule: constant or linear")
    ap.add_argument("--net-arch", type=int, nargs="+", help="baselines.sac.net_arch: hidden layer widths")
    ap.add_argument("--normalize-observations", action=argparse.BooleanOptionalAction,
                    help="baselines.sac.normalize_observations")
    ap.add_argument("--dynsyn", default="{}", help="baselines.dynsyn settings as JSON")
    ap.add_argument("--trials", type=int, default=4)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--base-seed", type=int, default=2026)
    ap.add_argument("--agents", nargs="+", default=["sac", "dynsyn"])
    ap.add_argument("--snapshot-every", type=int, default=100_000,
                    help="decisions between policy snapshots (beside --out, for benchmarks/learning_curve.py)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.snapshot_every < 1:
        ap.error(f"--snapshot-every {a.snapshot_every}: expected a positive number of decisions")
    if a.train_seeds is not None and a.seed is not None:
        ap.error("--train-seeds takes no --seed")
    try:
        train_seeds = seed_list(a.train_seeds) if a.train_seeds is not None else [a.seed]
    except ValueError as e:
        ap.error(f"--train-seeds {a.train_seeds}: expected seeds such as 0-7 or 0,3,5 ({e})")
    from hbc.study.design import trial_seed

    seeds = [trial_seed(a.base_seed, "baseline", i) for i in range(a.trials)]
    sac = {"timesteps": a.timesteps, "learning_starts": a.learning_starts, "episode_seconds": a.episode_seconds}
    sac |= {k: v for k, v in [("action_map", a.action_map), ("episode_end", a.episode_end), ("seed", a.seed),
                              ("alive_bonus", a.alive_bonus), ("train_freq", a.train_freq),
                              ("gradient_steps", a.gradient_steps), ("learning_rate", a.learning_rate),
                              ("learning_rate_schedule", a.learning_rate_schedule), ("net_arch", a.net_arch),
                              ("normalize_observations", a.normalize_observations)] if v is not None}
    from hbc.baselines.sac_settings import SacSettings
    from hbc.core.errors import ConfigError

    try:
        SacSettings.from_spec(sac)
    except ConfigError as e:
        ap.error(str(e))
    out_dir = Path(a.out).with_suffix("")
    runs = []  # (agent, the training's sac settings, its folder), agent by agent
    for agent in a.agents:
        for k in train_seeds:
            spec = sac if k is None else sac | {"seed": k}
            runs.append((agent, spec, out_dir if a.train_seeds is None else out_dir / f"train_seed{k}"))
    for _, _, folder in runs:
        folder.mkdir(parents=True, exist_ok=True)
    with ProcessPoolExecutor(a.jobs) as pool:
        futures = [pool.submit(train_and_evaluate, agent, a.model, a.model_path, spec, json.loads(a.dynsyn), seeds,
                               a.duration, folder, a.snapshot_every) for agent, spec, folder in runs]
        rows = [r for f in futures for r in f.result()]
    write_rows(a.out, rows)
    for r in rows:
        print(r, file=sys.stderr)


if __name__ == "__main__":
    main()
