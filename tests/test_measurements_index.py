"""docs/measurements/index.csv lists every file of docs/measurements/ once, with the command
that made it; every script, config and experiment entry it names exists."""

import csv
import re

from workflow_util import ROOT

MEASUREMENTS = ROOT / "docs/measurements"
INDEX = MEASUREMENTS / "index.csv"
# how the command is known: from the rows themselves (model, seeds, duration, settings), as the
# experiment entry gives it, rerun and found to give the same file, or rebuilt from the entry
RECORDED = {"rows", "log", "verified", "reconstructed"}
COLUMNS = ["file", "command", "config", "commit", "date", "machine", "entry", "recorded"]


def index_rows() -> list[dict]:
    with INDEX.open(newline="") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == COLUMNS
        return list(reader)


def test_every_measured_file_is_listed_once():
    listed = [r["file"] for r in index_rows()]
    assert len(listed) == len(set(listed)), "a file is listed twice"
    present = {p.name for p in MEASUREMENTS.iterdir() if p.name != INDEX.name}
    assert present - set(listed) == set(), "not in docs/measurements/index.csv"
    assert set(listed) - present == set(), "listed, but not in docs/measurements/"


def test_each_row_names_a_command_and_where_it_ran():
    for r in index_rows():
        assert r["command"].strip(), r["file"]
        assert re.fullmatch(r"[0-9a-f]{7,40}", r["commit"]), r
        assert re.fullmatch(r"2\d{3}-\d\d-\d\d", r["date"]), r
        assert r["machine"].strip() and r["recorded"] in RECORDED, r
        assert r["entry"].strip(), r["file"]


def test_every_script_config_and_entry_named_exists():
    for r in index_rows():
        named = re.findall(r"(?:benchmarks|workflow/scripts|\.ci)/[\w.-]+\.py|config/[\w.-]+\.yaml", r["command"])
        named += [r["config"]] if r["config"] else []
        named += [f"docs/experiments/{e}" for e in r["entry"].split()]
        for path in named:
            assert (ROOT / path).is_file(), f"{r['file']}: {path} does not exist"
        for sub in re.findall(r"\bhbc (\w+)", r["command"]):
            assert sub in {"simulate", "bench", "query", "render"}, f"{r['file']}: hbc {sub}"
