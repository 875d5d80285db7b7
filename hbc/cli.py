"""hbc command line: `hbc simulate`, `hbc bench`, `hbc query`, `hbc render`, `hbc export`."""

from __future__ import annotations

import argparse
import errno
import os
import signal
import sys

# MuJoCo picks its OpenGL backend when first imported (the controllers import it): without a
# display, offscreen rendering needs EGL (Mesa's libegl1), not GLFW
if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
    os.environ.setdefault("MUJOCO_GL", "egl")

from hbc.core.config import apply_overrides, config_from_dict, read_yaml  # noqa: E402
from hbc.core.errors import HbcError  # noqa: E402
from hbc.core.limits import QUERY_MEMORY_MB, QUERY_TIMEOUT, check_range  # noqa: E402
from hbc.study.registry import CONTROLLERS  # noqa: E402


def _config(args):
    values = (read_yaml(args.config, "config") or {}) if args.config else {}
    values = apply_overrides(values, args.set or [])
    config_from_dict(values)  # fail early on a bad value; the model's profile may add settings
    return values


def _common(p):
    p.add_argument("--model", help="model profile: myofullbody (default), ms-human-700")
    p.add_argument("--model-path", help="MJCF file of the model (required for ms-human-700)")
    p.add_argument("--profile", help="a profile YAML of your own, instead of the shipped one")
    p.add_argument("--config", help="YAML with controller/planner/cost settings (see hbc/core/config.py); "
                   "they override the model profile's settings, which override the defaults")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override one setting, e.g. planner.particles=32")


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="hbc", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    s = sub.add_parser("simulate", help="run one seeded trial and write it as Parquet")
    _common(s)
    s.add_argument("--condition", default="healthy", help="healthy (default) or injured")
    s.add_argument("--controller", default="hbc", choices=list(CONTROLLERS),
                   help="hbc (default), or a baseline: posture hold, passive, a trained SAC or DynSyn policy")
    s.add_argument("--policy", help="the trained policy (.zip) of --controller sac or dynsyn")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--duration", type=float, default=5.0, help="simulated seconds")
    s.add_argument("--out", required=True, help="summary Parquet; frames go to <name>.frames.parquet")
    s.add_argument("--quiet", action="store_true", help="no progress line")
    b = sub.add_parser("bench", help="stepping, rollout and trial speed, measured side by side")
    _common(b)
    b.add_argument("--duration", type=float, default=5.0, help="simulated seconds of the trial measured")
    b.add_argument("--seed", type=int, default=0)
    b.add_argument("--against", action="append", metavar="KEY=VALUE",
                   help="a setting of a second configuration measured first in the same run and compared "
                        "(e.g. the old defaults: planner.rollout_arms=moving)")
    b.add_argument("--contact", action="append", metavar="KEY=VALUE",
                   help="the profile's contact settings changed for these settings (e.g. cone=elliptic, "
                        "impratio=100, feet_condim=4)")
    b.add_argument("--against-contact", action="append", metavar="KEY=VALUE",
                   help="the profile's contact settings of the second configuration, measured first in the "
                        "same run; 'none': the contact as the model file loads")
    q = sub.add_parser("query", help="run SQL on the study's views trials, frames, events; print a table")
    q.add_argument("sql", help='e.g. "SELECT condition, avg(fall_duration) FROM events GROUP BY ALL"')
    q.add_argument("--results", default="results", help="the workflow's results folder (default: results)")
    q.add_argument("--csv", action="store_true", help="print CSV instead of a table")
    q.add_argument("--max-rows", type=int, default=40, help="rows shown in a table (default: 40)")
    q.add_argument("--timeout", type=float, default=QUERY_TIMEOUT,
                   help=f"seconds before the query is stopped (default: {QUERY_TIMEOUT:g})")
    q.add_argument("--memory-limit", type=int, default=QUERY_MEMORY_MB, metavar="MB",
                   help=f"DuckDB's memory for the query, in MB (default: {QUERY_MEMORY_MB})")
    q.add_argument("--partial", action="store_true",
                   help="query a results folder that does not match its study plan: the shards that do, "
                        "with what is missing named")
    r = sub.add_parser("render", help="replay a recorded trial as an MP4 video or one PNG frame (headless)")
    r.add_argument("trial", help="a trial id under --results, or an `hbc simulate` output (.parquet)")
    r.add_argument("--out", required=True, help="fall.mp4 (every 1/fps s) or frame.png (one frame)")
    r.add_argument("--results", default="results", help="the workflow's results folder (default: results)")
    r.add_argument("--model-path", help="MJCF file of the trial's model (required for ms-human-700)")
    r.add_argument("--profile", help="the trial's profile YAML, for a model of your own")
    r.add_argument("--fps", type=float, default=30.0)
    r.add_argument("--time", type=float, help="for .png: the frame nearest this time (default: the last)")
    r.add_argument("--width", type=int, default=640)
    r.add_argument("--height", type=int, default=480)
    r.add_argument("--partial", action="store_true",
                   help="read a results folder that does not match its study plan (see hbc query --partial)")
    r.add_argument("--muscles", choices=("none", "changed", "all"), default="none",
                   help="tendons drawn: none (fastest), only those the condition changed (in red), or all")
    e = sub.add_parser("export", help="write trials as OpenSim (.mot, .sto, external loads) and C3D files")
    e.add_argument("trials", nargs="*", metavar="TRIAL",
                   help="trial ids under --results, or `hbc simulate` outputs (.parquet)")
    e.add_argument("--query", metavar="SQL", help="the trials a query picks (its trial_id column), e.g. "
                   "\"SELECT trial_id FROM trials WHERE outcome = 'fell'\"")
    e.add_argument("--out", required=True, help="folder to write into: one folder per trial")
    e.add_argument("--format", nargs="+", choices=("opensim", "c3d"), default=["opensim", "c3d"],
                   help="opensim, c3d or both (default)")
    e.add_argument("--results", default="results", help="the workflow's results folder (default: results)")
    e.add_argument("--model-path", help="MJCF file of the trials' model (required for ms-human-700)")
    e.add_argument("--profile", help="the trials' profile YAML, for a model of your own")
    e.add_argument("--partial", action="store_true",
                   help="read a results folder that does not match its study plan (see hbc query --partial)")
    return ap


def _export(args) -> None:
    from hbc.analysis.export import export_requests, export_trials

    requests, out = export_requests(args.trials, args.query, args.out, args.results, args.partial)
    export_trials(requests, out, tuple(args.format), args.model_path, args.profile,
                  progress=lambda k, n, trial, folder: print(f"{k}/{n} {trial} -> {folder}", flush=True))


def _render(args) -> None:
    from hbc.analysis.render import load_trial, render, view_of
    from hbc.model.build import build
    from hbc.records.tables import writable

    check_range("--fps", args.fps, "fps")
    for name in ("width", "height"):
        check_range(f"--{name}", getattr(args, name), "image_pixels")
    if args.time is not None:
        check_range("--time", args.time, "time")
    writable(args.out)

    trial = load_trial(args.trial, args.results, partial=args.partial)
    model, profile, _ = build(trial.row["model"], args.model_path, profile_path=args.profile)
    view = view_of(trial, args.muscles, width=args.width, height=args.height)
    n = render(trial, model, profile, args.out, view, fps=args.fps, at=args.time)
    print(f"{trial.row['trial_id']}: {n} frame{'s' if n != 1 else ''} -> {args.out}")


def _query(args) -> None:
    from hbc.records.database import query

    check_range("--max-rows", args.max_rows, "query_rows")
    check_range("--timeout", args.timeout, "query_timeout")
    check_range("--memory-limit", args.memory_limit, "query_memory_mb")

    def emit(result):
        if args.csv:
            result.pl().write_csv(sys.stdout)
        else:
            result.show(max_rows=args.max_rows, max_width=10_000)

    query(args.sql, args.results, emit, partial=args.partial, timeout=args.timeout,
          memory_limit_mb=args.memory_limit)


def _simulate(args, values) -> dict:
    from hbc.model.condition import condition_by_name
    from hbc.records.tables import frames_path, writable
    from hbc.study import registry
    from hbc.study.runner import check_duration, check_seed, run_seeds
    from hbc.trial.setup import prepare

    check_duration(args.duration)
    check_seed(args.seed)
    for path in (args.out, frames_path(args.out)):
        writable(path)
    condition = condition_by_name(args.condition)
    if args.controller in registry.LEARNED and not args.policy:
        raise HbcError(f"--controller {args.controller} needs --policy (a policy trained by the workflow's "
                       "train_policy rule)")
    if args.policy and not os.path.isfile(args.policy):
        raise HbcError(f"--policy {args.policy}: no such file")
    setup = prepare(args.model, condition, values, args.model_path, args.profile)
    options = {"policy": args.policy} if args.controller in registry.LEARNED else {}
    controller = registry.make(args.controller, setup, **options)
    interrupt, previous = _DeferredInterrupt(), signal.getsignal(signal.SIGINT)
    if previous is signal.default_int_handler:
        signal.signal(signal.SIGINT, interrupt)
    try:
        return run_seeds(setup, [args.seed], args.duration, controller=controller, trials_out=args.out,
                         frames_out=frames_path(args.out), progress=None if args.quiet else sys.stderr,
                         progress_every=2.0, stop_requested=interrupt.__bool__)[0]
    finally:
        signal.signal(signal.SIGINT, previous)


class _DeferredInterrupt:
    """Ctrl-C asks the trial to stop at its next step; a second Ctrl-C stops at once."""

    def __init__(self):
        self.requested = False

    def __call__(self, signum, frame):
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def __bool__(self):
        return self.requested


def _contact_changes(args, given: list[str] | None, flag: str) -> dict | None:
    """--contact KEY=VALUE pairs as {key: value}, checked before any compute."""
    if not given:
        return None
    from hbc.model.build import contact_changes, profile_source
    from hbc.model.profile import load_profile_file

    return contact_changes(given, load_profile_file(profile_source(args.model, args.profile)), flag)


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    try:
        if args.command == "query":
            _query(args)
            return 0
        if args.command == "render":
            _render(args)
            return 0
        if args.command == "export":
            _export(args)
            return 0
        values = _config(args)
        if args.command == "simulate":
            row = _simulate(args, values)
            print(f"{row['trial_id']}: {row['outcome']}"
                  + (f", fall onset {row['fall_onset_time']:.3f} s" if row["fall_onset_time"] is not None else "")
                  + f" ({row['wall_time']:.1f} s wall) -> {args.out}")
        elif args.command == "bench":
            from hbc.study.runner import check_duration, check_seed

            from .bench import run_bench

            check_duration(args.duration)
            check_seed(args.seed)

            if args.against:
                config_from_dict(apply_overrides(values, args.against))
            contact = _contact_changes(args, args.contact, "--contact")
            against_contact = ("none" if args.against_contact == ["none"]
                               else _contact_changes(args, args.against_contact, "--against-contact"))
            run_bench(args.model, values, args.model_path, args.profile, args.duration, args.seed, args.against,
                      contact, against_contact)
    except HbcError as e:
        print(f"hbc: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\nhbc: interrupted, no output written", file=sys.stderr)
        return 130
    except OSError as e:  # a full disk, a folder gone: the old files stay as they were
        where = f" ({e.filename})" if e.filename else ""
        why = e.strerror or (str(e).splitlines() or [errno.errorcode.get(e.errno, type(e).__name__)])[0]
        print(f"hbc: error: {why}{where}; nothing was written",
              file=sys.stderr)
        return 2
    return 0
