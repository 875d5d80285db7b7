"""Running the workflow in a copy of the repository, for the workflow, SLURM and fault tests."""

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import polars as pl
from polars.testing import assert_frame_equal

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
WORKFLOW_FILES = ("Snakefile", "workflow", "config", "data", "envs", "cluster")


def load_script(relative: str):
    """A script of the repository that is not a package module (docs/findings.py, say), imported."""
    path = ROOT / relative
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def copy_workflow(dest: Path) -> Path:
    dest.mkdir(parents=True, exist_ok=True)
    for name in WORKFLOW_FILES:
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dest / name)
    return dest


def snakemake(workdir, *args, check=True, timeout=600):
    """snakemake on config/tiny.yaml in `workdir`."""
    r = subprocess.run([*SNAKEMAKE, "--config", "study=config/tiny.yaml", *args], cwd=workdir,
                       capture_output=True, text=True, timeout=timeout)
    if check and r.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    return r


def assert_same_records(a: Path, b: Path, ignore=("wall_time",)):
    """Two Parquet files hold the same rows (NaN equal to NaN), but for timing columns."""
    x, y = pl.read_parquet(a), pl.read_parquet(b)
    drop = [c for c in ignore if c in x.columns]
    assert_frame_equal(x.drop(drop), y.drop(drop), check_exact=True)
