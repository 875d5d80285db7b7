"""What the trial benchmarks share: seed lists, per-trial rows appended to a CSV as they finish,
and CSV rows read and written whole."""

import csv
import time
from concurrent.futures import as_completed


def seed_list(text: str) -> list[int]:
    """'1-20', '1,4,7' or '1-5,9' as a list of seeds."""
    seeds = []
    for part in text.split(","):
        first, _, last = part.partition("-")
        seeds += list(range(int(first), int(last or first) + 1))
    return seeds


def contact_profile(model: str, profile_path: str | None, contact: tuple[str, ...], folder) -> str | None:
    """The profile a trial runs: profile_path (None: the model's shipped one) with its contact
    settings changed by KEY=VALUE items, or without them for ("none",) (the contact as the
    model file loads), written into folder; profile_path itself when contact is empty.
    Checked as the profile's `contact:` section, so calling it first refuses bad items."""
    from hbc.core.errors import HbcError
    from hbc.model.build import contact_changes
    from hbc.model.profile import contact_variant, load_profile_file

    if not contact:
        return profile_path
    if "none" in contact:
        if len(contact) > 1:
            raise HbcError("--contact none takes no other --contact")
        return str(contact_variant(profile_path or model, None, folder))
    changes = contact_changes(list(contact), load_profile_file(profile_path or model))
    return str(contact_variant(profile_path or model, changes, folder))


def append_rows(futures, path, describe) -> list[dict]:
    """Append each future's row (a dict) to the CSV at path as it finishes, with a header if the
    file is new, and print describe(row) with the count and an ETA. Returns the rows."""
    rows, start = [], time.time()
    with open(path, "a", newline="") as fh:
        writer = None
        for fut in as_completed(futures):
            row = fut.result()
            rows.append(row)
            if writer is None:
                writer = csv.DictWriter(fh, fieldnames=list(row))
                if fh.tell() == 0:
                    writer.writeheader()
            writer.writerow(row)
            fh.flush()
            wall = time.time() - start
            eta = wall / len(rows) * (len(futures) - len(rows))
            print(f"[{len(rows)}/{len(futures)}, {wall:.0f} s, ETA {eta:.0f} s] {describe(row)}", flush=True)
    return rows


def read_rows(path) -> list[dict]:
    """A CSV's rows as dicts of strings."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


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
