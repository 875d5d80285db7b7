"""Write the workflow's conda environment (envs/hbc.yaml) from the lock: Python 3.11 from
conda-forge, and every locked package at its locked version from pip, so that a rule run
with `snakemake --sdm conda` has the packages a locked install has.

python envs/conda_env.py envs/requirements.lock envs/hbc.yaml   (envs/refresh-lock runs it)
"""

import re
import sys
from pathlib import Path

PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==(\S+)")

HEADER = """\
# Conda environment of every rule (snakemake --sdm conda), written by envs/conda_env.py from
# envs/requirements.lock: do not edit, run envs/refresh-lock. The packages are the lock's, at
# its versions, from pip; hbc itself from this repository. torch's CPU build comes from the
# PyTorch index.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - --extra-index-url https://download.pytorch.org/whl/cpu
"""


def pins(lock: str) -> list[tuple[str, str]]:
    """(name, version) of every package the lock pins, in its order."""
    return [(m[1], m[2]) for line in lock.splitlines() if (m := PIN.match(line))]


def conda_env(lock: str) -> str:
    lines = [f"      - {name}=={version}\n" for name, version in pins(lock)]
    return HEADER + "".join(lines) + "      - -e ..\n"


if __name__ == "__main__":
    lock, out = sys.argv[1:3]
    Path(out).write_text(conda_env(Path(lock).read_text()))
