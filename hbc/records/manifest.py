"""The study plan a results folder was built from (`results/study_plan.json`, rule study_plan):
every shard file the plan expects, the key of the params that made it, and the command that
rebuilds the folder. `hbc query`, `hbc render` and the benchmarks read a results folder only
through it: a missing, extra or stale shard is named in one line instead of being left out of
(or mixed into) the answer.

A shard's key is a hash of its rule's params (model, duration, seeds, condition, settings,
code version): the simulate_shard job writes it into its files' metadata, and the plan lists
it, so a shard made for another config or by other code reads as stale.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from hbc.core.errors import HbcError
from hbc.records.tables import MARKED_METADATA, atomic_write, checked_metadata

PLAN_FILE = "study_plan.json"
KINDS = ("trials", "frames", "muscles")
DEFAULT_COMMAND = "snakemake --cores 2"


def shard_key(params: dict) -> str:
    return hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()[:16]


def write_plan(path: str | Path, files: dict[str, dict], command: str) -> None:
    """files: path relative to the results folder -> the metadata its file must carry (keys
    of records.MARKED_METADATA, which a checked file's mark keeps)."""
    unknown = {k for want in files.values() for k in want} - set(MARKED_METADATA)
    if unknown:
        raise ValueError(f"a study plan checks only {', '.join(MARKED_METADATA)}, not {', '.join(sorted(unknown))}")
    text = json.dumps({"command": command, "files": files}, sort_keys=True, indent=1)
    atomic_write(path, lambda tmp: Path(tmp).write_text(text + "\n"))


def read_plan(results: str | Path) -> dict | None:
    path = Path(results) / PLAN_FILE
    try:
        plan = json.loads(path.read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as e:
        raise HbcError(f"unreadable study plan {path}: {e}") from None
    if not (isinstance(plan, dict) and isinstance(plan.get("files"), dict) and isinstance(plan.get("command"), str)):
        raise HbcError(f"unreadable study plan {path}: expected command and files")
    return plan


def command_for(path: str | Path) -> str:
    """The command that rebuilds the results folder a shard file lies in (results/<kind>/
    condition=<c>/shard-<k>.parquet), as its study plan gives it."""
    parents = Path(path).parents
    plan = read_plan(parents[2]) if len(parents) > 2 else None
    return plan["command"] if plan else DEFAULT_COMMAND


def rebuild_hint(path: str | Path) -> str:
    return f"rm {path} && {command_for(path)}"


class ResultFiles:
    """The shard files of a results folder, checked against its study plan.

    files[kind]: the paths (relative to the folder) a reader reads; problems: what did not
    match, one phrase each (empty when the folder matches its plan)."""

    def __init__(self, results: str | Path, kinds=KINDS):
        self.results = Path(results)
        plan = read_plan(self.results)
        self.command = plan["command"] if plan else DEFAULT_COMMAND
        self.files: dict[str, list[str]] = {}
        self.problems: list[str] = []
        present = {kind: sorted(str(p.relative_to(self.results)) for p in (self.results / kind).glob("**/*.parquet"))
                   for kind in KINDS}
        if plan is None:
            self.problems.append(f"no study plan ({self.results / PLAN_FILE}; the workflow writes it)")
            self.files = {kind: present[kind] for kind in kinds}
            return
        missing, extra, stale, unreadable = [], [], [], []
        for kind in KINDS:
            planned = {f: want for f, want in plan["files"].items() if f.split("/", 1)[0] == kind}
            extra += [f for f in present[kind] if f not in planned]
            missing += [f for f in sorted(planned) if f not in present[kind]]
            good = []
            for f in sorted(set(planned) & set(present[kind])):
                try:
                    meta = checked_metadata(self.results / f)
                except HbcError:  # a footer that cannot be read (a truncated write)
                    unreadable.append(f)
                    continue
                if any(meta.get(k) != v for k, v in planned[f].items()):
                    stale.append(f)
                else:
                    good.append(f)
            if kind in kinds:
                self.files[kind] = good
        for what, names in (("missing", missing), ("not in the plan", extra), ("from another config or code", stale),
                            ("unreadable", unreadable)):
            if names:
                more = f" and {len(names) - 1} more" if len(names) > 1 else ""
                self.problems.append(f"{len(names)} shard file{'s' if len(names) > 1 else ''} {what} ({names[0]}{more})")

    def check(self, partial: bool = False) -> None:
        """HbcError (one line) unless the folder matches its plan or partial is asked for
        (every reader of a results folder takes --partial)."""
        if self.problems and not partial:
            raise HbcError(f"{self.results} does not match its study plan: {'; '.join(self.problems)}. "
                           f"Rebuild it: {self.command} (or read what is there with --partial)")

    def paths(self, kind: str) -> list[Path]:
        return [self.results / f for f in self.files.get(kind, [])]
