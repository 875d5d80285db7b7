"""What the trial benchmarks share: seed lists, per-trial rows appended to a CSV as they finish,
CSV rows read and written whole, and the command line and reading of trials' frames files."""

import csv
import os
import time
from concurrent.futures import as_completed
from pathlib import Path


def seed_list(text: str) -> list[int]:
    """'1-20', '1,4,7' or '1-5,9' as a list of seeds."""
    seeds = []
    for part in text.split(","):
        first, _, last = part.partition("-")
        seeds += list(range(int(first), int(last or first) + 1))
    return seeds


def variant_profile(model: str, profile_path: str | None, contact: tuple[str, ...], folder,
                    hold: tuple[str, ...] = (), spread: tuple[str, ...] = ()) -> str | None:
    """The profile a trial runs: profile_path (None: the model's shipped one) with its contact
    settings changed by KEY=VALUE items, or without them for ("none",) (the contact as the
    model file loads), the joints in `hold` taken out of its planned joints (the low-level
    controller then holds them at the natural posture), and sampling spreads set by JOINT=RAD
    items in `spread` (a planned joint's changed; a joint the profile does not plan added to
    its planned joints, after them), written into folder; profile_path itself when there is no
    change. Checked before any compute: bad contact items, a held joint the profile does not
    plan, and a spread for a held joint or that is not a positive finite number are refused;
    whether an added joint is in the model is checked where the model is built."""
    import math

    import yaml

    from hbc.core.errors import HbcError
    from hbc.model.build import contact_changes
    from hbc.model.profile import contact_variant, load_profile_file

    if "none" in contact and len(contact) > 1:
        raise HbcError("--contact none takes no other --contact")
    raw = load_profile_file(profile_path or model)
    unknown = [j for j in hold if j not in (raw.get("planned_joints") or {})]
    if unknown:
        raise HbcError(f"--hold {unknown[0]}: not one of the profile's planned joints "
                       f"({', '.join(raw.get('planned_joints') or {})})")
    spreads = {}
    for item in spread:
        joint, _, value = item.partition("=")
        if joint in hold:
            raise HbcError(f"--spread {item}: {joint!r} is held (--hold), not planned")
        try:
            spreads[joint] = float(value)
        except ValueError:
            spreads[joint] = math.nan
        if not (math.isfinite(spreads[joint]) and spreads[joint] > 0):
            raise HbcError(f"--spread {item}: the spread must be a positive number of radians")
    if not contact and not hold and not spreads:
        return profile_path
    path = profile_path or model
    if "none" in contact:
        path = contact_variant(path, None, folder)
    elif contact:
        path = contact_variant(path, contact_changes(list(contact), raw), folder)
    if hold or spreads:
        raw = load_profile_file(path)
        raw["planned_joints"] = {**{j: spreads.get(j, s) for j, s in raw["planned_joints"].items() if j not in hold},
                                 **{j: s for j, s in spreads.items() if j not in raw["planned_joints"]}}
        path = Path(folder) / f"{raw['name']}.yaml"
        path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return str(path)


def append_rows(futures, path, describe) -> list[dict]:
    """Append each future's row (a dict) to the CSV at path as it finishes, with a header if the
    file is new, and print describe(row) with the count and an ETA. Returns the rows. A file
    whose header lacks a column of the new rows is first rewritten with that column (empty in
    its old rows), so that a run resumed after a column was added stays one table."""
    rows, start, fh, writer = [], time.time(), None, None
    try:
        for fut in as_completed(futures):
            row = fut.result()
            rows.append(row)
            if writer is None:
                header = csv_header(path)
                columns = header + [k for k in row if k not in header]
                if header and columns != header:
                    write_rows(path, [dict.fromkeys(columns, "") | r for r in read_rows(path)])
                fh = open(path, "a", newline="")
                writer = csv.DictWriter(fh, fieldnames=columns, restval="")
                if not header:
                    writer.writeheader()
            writer.writerow(row)
            fh.flush()
            wall = time.time() - start
            eta = wall / len(rows) * (len(futures) - len(rows))
            print(f"[{len(rows)}/{len(futures)}, {wall:.0f} s, ETA {eta:.0f} s] {describe(row)}", flush=True)
    finally:
        if fh is not None:
            fh.close()
    return rows


def csv_header(path) -> list[str]:
    """The columns of the CSV at path; none when it is missing or empty."""
    try:
        with open(path, newline="") as fh:
            return next(csv.reader(fh), [])
    except FileNotFoundError:
        return []


def read_rows(path) -> list[dict]:
    """A CSV's rows as dicts of strings."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def add_rows(path, rows: list[dict]) -> None:
    """rows appended to the CSV at path (written whole again, as write_rows does; a new file if
    there is none)."""
    write_rows(path, (read_rows(path) if os.path.exists(path) else []) + rows)


def frames_parser(doc: str, out: str):
    """The command line of a benchmark that reads trials' frames files (`standing_rate.py
    --frames`): the files, --label (the arm, as the rows should say) and --out (CSV, default out);
    parse it with parse_frames."""
    import argparse

    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("frames", nargs="+")
    ap.add_argument("--label", default="", help="the arm the frames come from, as the rows should say")
    ap.add_argument("--out", default=out)
    return ap


def parse_frames(ap):
    """frames_parser's arguments, a missing frames file refused (exit 2) before any is read."""
    a = ap.parse_args()
    missing = [f for f in a.frames if not os.path.isfile(f)]
    if missing:
        ap.error(f"no frames file {missing[0]}")
    return a


def read_frames(path, columns: list[str]) -> tuple[list[str], dict, object]:
    """A frames file's support point names, the columns asked for (lists, by name), and the
    support points as an (n, k, 3) array."""
    import json

    import numpy as np
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    names = json.loads(table.schema.metadata[b"hbc.support_points"])
    t = table.select(list(dict.fromkeys(["time", "support_points", *columns]))).to_pydict()
    points = np.asarray(t["support_points"], float).reshape(len(t["time"]), len(names), 3)
    return names, t, points


def write_rows(path, rows: list[dict]) -> None:
    """rows (dicts) as a CSV at path, written to a temporary name and renamed; the columns are
    every key of the rows, in the order they first appear."""
    from hbc.records.tables import atomic_write

    def write(tmp):
        with open(tmp, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(dict.fromkeys(k for r in rows for k in r)))
            w.writeheader()
            w.writerows(rows)

    atomic_write(path, write)
