"""The repository speaks of the project, not of how it was built: no work-item or session
numbers and no results dated relative to their writing in its code, configs, profiles and docs
(experiment entries are dated by date and commit instead)."""

import re
import subprocess

from workflow_util import ROOT

TEXT = re.compile(r"\.(md|py|ya?ml|smk|sql|rst|toml|txt|cfg)$|(^|/)(Snakefile|run|same-records|refresh-lock)$")
# built from parts, so that this file does not match itself
NARRATION = re.compile(r"\b(" + "issue|session|work item" + r")s? #?\d+|\btoday(?:'s)?\b", re.IGNORECASE)


def test_no_history_narration_in_the_repository():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    found = []
    for name in files:
        if name.startswith("docs/measurements/") or not TEXT.search(name) or not (ROOT / name).is_file():
            continue
        for n, line in enumerate((ROOT / name).read_text(errors="replace").splitlines(), 1):
            if NARRATION.search(line):
                found.append(f"{name}:{n}: {line.strip()[:100]}")
    assert not found, "\n".join(found)
