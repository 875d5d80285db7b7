"""The lock (envs/requirements.lock) pins every dependency pyproject.toml names, with hashes,
at a version pyproject.toml allows; the conda environment has the same pins; each trial
records the lock it ran against."""

import hashlib
import re
import sys
import tomllib

import numpy
import pytest
from packaging.requirements import Requirement

from hbc.records import environment

from workflow_util import ROOT

LOCK = (ROOT / "envs/requirements.lock").read_text()


def locked_entries(text: str) -> dict[str, tuple[str, list[str]]]:
    """{name: (version, hashes)} of each pin in a pip-compile lock."""
    out = {}
    for block in re.split(r"\n(?=[A-Za-z0-9])", text):
        m = re.match(r"([A-Za-z0-9][A-Za-z0-9._-]*)==(\S+)", block)
        if m:
            out[environment.canonicalize_name(m[1])] = (m[2], re.findall(r"--hash=sha256:([0-9a-f]{64})", block))
    return out


def project_requirements() -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    names = project["dependencies"] + [r for extra in project["optional-dependencies"].values() for r in extra]
    return [Requirement(r) for r in names]


def test_the_lock_pins_every_dependency_with_hashes_at_an_allowed_version():
    entries = locked_entries(LOCK)
    requirements = project_requirements()
    assert len(requirements) > 20
    for req in requirements:
        name = environment.canonicalize_name(req.name)
        assert name in entries, f"{req.name} is not in the lock: run envs/refresh-lock"
        pinned, hashes = entries[name]
        assert req.specifier.contains(pinned, prereleases=True), f"{req.name}=={pinned} is outside {req.specifier}"
    for name, (pinned, hashes) in entries.items():
        assert hashes, f"{name}=={pinned} has no hash"


def test_the_lock_is_for_the_interpreter_ci_installs():
    assert "with Python 3.11" in LOCK and "envs/refresh-lock" in LOCK
    assert (ROOT / "envs/refresh-lock").stat().st_mode & 0o111
    assert sys.version_info[:2] == (3, 11)


def test_the_conda_environment_has_the_lock_pins():
    sys.path.insert(0, str(ROOT / "envs"))
    try:
        import conda_env
    finally:
        sys.path.remove(str(ROOT / "envs"))
    written = (ROOT / "envs/hbc.yaml").read_text()
    assert written == conda_env.conda_env(LOCK), "envs/hbc.yaml is not the lock's: run envs/refresh-lock"
    pinned = dict(re.findall(r"^      - ([A-Za-z0-9][A-Za-z0-9._-]*)==(\S+)$", written, re.M))
    assert {environment.canonicalize_name(k): v for k, v in pinned.items()} == {
        k: v for k, (v, _) in locked_entries(LOCK).items()}


def test_installed_packages_are_compared_with_the_lock():
    pins = {"numpy": "2.4.6", "mujoco": "4.0.1", "torch": "2.13.0+cpu"}
    assert environment.lock_differences(pins, {"numpy": "2.4.6", "mujoco": "4.0.1", "torch": "2.13.0+cpu"}) == []
    assert environment.lock_differences(pins, {"numpy": "2.4.5", "mujoco": "4.0.1"}) == [
        "numpy 2.4.5 (2.4.6)", "torch missing (2.13.0+cpu)"]
    assert environment.lock_pins("Foo_Bar==1.2 \\\n    --hash=sha256:00\n# via x\n") == {"foo-bar": "1.2"}


@pytest.mark.parametrize("locked", ["installed", "0.0.1"])
def test_a_trial_records_the_lock_digest_and_what_differs_from_it(tmp_path, monkeypatch, locked):
    installed = numpy.__version__
    text = f"numpy=={installed if locked == 'installed' else locked} \\\n    --hash=sha256:{'0' * 64}\n"
    lock = tmp_path / "requirements.lock"
    lock.write_text(text)
    monkeypatch.setattr(environment, "LOCK", lock)
    environment.lock_record.cache_clear()
    try:
        record = environment.versions()
    finally:
        environment.lock_record.cache_clear()
    assert record["lock"] == hashlib.sha256(text.encode()).hexdigest()[:16]
    assert record["lock_differs"] == ("" if locked == "installed" else f"numpy {installed} (0.0.1)")
    assert {"hbc", "mujoco", "numpy", "python", "cpu"} <= set(record)
