"""The software and machine a trial ran on, recorded with it: the versions of the packages
that decide its numbers, the interpreter and CPU, and the lock (envs/requirements.lock) the
environment should match, by its digest and by the installed packages that differ from it."""

import hashlib
import platform
import re
from functools import cache
from importlib.metadata import PackageNotFoundError, distributions, version
from pathlib import Path

LOCK = Path(__file__).resolve().parents[2] / "envs" / "requirements.lock"
RECORDED_PACKAGES = ("hbc", "mujoco", "numpy", "musclemimic-models", "pyarrow")
_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==(\S+)")


def canonicalize_name(name: str) -> str:
    """A distribution's name as the package index compares it (PEP 503)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def lock_pins(text: str) -> dict[str, str]:
    """The lock's pins, {canonical name: version}."""
    return {canonicalize_name(m[1]): m[2] for line in text.splitlines() if (m := _PIN.match(line))}


def installed_versions() -> dict[str, str]:
    return {canonicalize_name(d.metadata["Name"]): d.version for d in distributions() if d.metadata["Name"]}


def lock_differences(pins: dict[str, str], installed: dict[str, str]) -> list[str]:
    """Each locked package installed at another version, or not installed: 'name installed (lock)'."""
    return [f"{name} {installed.get(name, 'missing')} ({pinned})"
            for name, pinned in sorted(pins.items()) if installed.get(name) != pinned]


@cache  # once a process, not once a trial
def lock_record() -> dict[str, str]:
    """The lock's sha256 (first 16 hex digits) and the installed packages that differ from it;
    'unknown' where hbc is installed without its repository's lock."""
    try:
        text = LOCK.read_text()
    except OSError:
        return {"lock": "unknown", "lock_differs": "unknown"}
    differs = lock_differences(lock_pins(text), installed_versions())
    return {"lock": hashlib.sha256(text.encode()).hexdigest()[:16], "lock_differs": ", ".join(differs)}


def package_versions() -> dict[str, str]:
    out = {}
    for name in RECORDED_PACKAGES:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "unknown"
    return out


@cache
def machine() -> dict[str, str]:
    """The interpreter and the CPU a trial ran on: with the same versions, another machine may
    round differently, and a pushed trial near its threshold then flips."""
    cpu, fields = platform.processor() or "unknown", {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                if not key.strip():
                    break  # the first processor's block is enough
                fields.setdefault(key.strip(), value.strip())
    except OSError:
        pass
    cpu = fields.get("model name", cpu)
    # a model name can cover several chips ("AMD EPYC"); family and model tell them apart
    chip = ", ".join(f"{k} {fields[k]}" for k in ("cpu family", "model") if k in fields)
    return {"python": platform.python_version(), "cpu": f"{cpu} ({chip + ', ' if chip else ''}{platform.machine()})"}


def versions() -> dict[str, str]:
    """What a trial's `versions` column holds."""
    return {**package_versions(), **machine(), **lock_record()}
