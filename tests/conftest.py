import os
from pathlib import Path

import pytest

_DEFAULT = Path(__file__).resolve().parents[1].parent / "shared/models/ms-human-700/mj_fullbody_simple.xml"


@pytest.fixture(scope="session")
def ms_human_path():
    p = Path(os.environ.get("HBC_MS_HUMAN_700", _DEFAULT))
    return p if p.is_file() else None


@pytest.fixture(scope="session")
def study(tmp_path_factory):
    """config/tiny.yaml run for real with the local executor (about half a minute)."""
    from workflow_util import copy_workflow, snakemake

    wd = copy_workflow(tmp_path_factory.mktemp("study"))
    snakemake(wd, "--cores", "2")
    return wd
