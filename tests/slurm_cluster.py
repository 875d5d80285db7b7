"""A one-node SLURM cluster on this machine from Debian's packages (munge, slurmctld, slurmd,
slurm-client), started for the SLURM test and taken down after it.

The configuration must sit at /etc/slurm/slurm.conf: srun inside a job does not see
SLURM_CONF. Without accounting sacct fails, so jobs are polled with squeue, which keeps
finished jobs for MinJobAge seconds.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

PACKAGES = ["munge", "slurmctld", "slurmd", "slurm-client"]
COMMANDS = ["munged", "slurmctld", "slurmd", "sbatch", "squeue", "srun"]
CONF = Path("/etc/slurm/slurm.conf")
MARK = "# written by hbc's SLURM test; removed when it ends"


def _sbin_on_path() -> None:
    """The daemons live in /usr/sbin, which a non-login shell's PATH may lack."""
    parts = os.environ.get("PATH", "").split(os.pathsep)
    os.environ["PATH"] = os.pathsep.join(parts + [d for d in ("/usr/sbin", "/sbin") if d not in parts])


def _missing_commands() -> list[str]:
    return [c for c in COMMANDS if not shutil.which(c)]


def _pid(pidfile: Path) -> int | None:
    try:
        return int(pidfile.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def _terminate(pid: int | None) -> None:
    if pid is not None:
        try:
            os.kill(pid, signal.SIGTERM)
        except ProcessLookupError:
            pass


def stop_stale_cluster(conf: Path = CONF, wait: float = 10.0) -> bool:
    """Take down a test cluster that an interrupted run left behind: its configuration still
    carries MARK, and names the daemons' pid files. Returns whether there was one.

    A killed pytest never reaches the fixture's `finally`, and the daemons outlive it, so the
    next run would otherwise find "a slurmctld already running" and skip."""
    text = conf.read_text() if conf.exists() else ""
    if MARK not in text:
        return False
    pids = [p for f in re.findall(r"^Slurm(?:ctld|d)PidFile=(.+)$", text, re.MULTILINE)
            if (p := _pid(Path(f))) is not None]
    for p in pids:
        _terminate(p)
    deadline = time.monotonic() + wait
    while time.monotonic() < deadline and any(_alive(p) for p in pids):
        time.sleep(0.2)
    conf.unlink()
    return True


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a zombie child of ours has exited already
        return Path(f"/proc/{pid}/stat").read_text().split(") ", 1)[1][0] != "Z"
    except (OSError, IndexError):
        return True


def why_not() -> str | None:
    """The reason this machine cannot host the test cluster, or None."""
    _sbin_on_path()
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        return "starting SLURM daemons needs root"
    if CONF.exists() and MARK not in CONF.read_text():
        return f"{CONF} exists and is not the test's own: not replacing a real SLURM configuration"
    stop_stale_cluster()
    if subprocess.run(["pgrep", "-x", "slurmctld"], capture_output=True).returncode == 0:
        return "a slurmctld is already running"
    if _missing_commands():
        if not shutil.which("apt-get"):
            return f"SLURM is not installed ({', '.join(_missing_commands())} missing) and there is no apt-get"
        r = subprocess.run(["apt-get", "install", "-y", "-q", *PACKAGES], capture_output=True, text=True,
                           env={**os.environ, "DEBIAN_FRONTEND": "noninteractive"}, timeout=600)
        if r.returncode != 0:
            last = (r.stderr.strip() or r.stdout.strip()).splitlines()[-1:] or ["?"]
            return f"could not install Debian's {' '.join(PACKAGES)}: {last[0]}"
    return None


def _node_line() -> str:
    out = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, check=True).stdout
    fields = dict(kv.split("=", 1) for kv in out.split() if "=" in kv)
    return f"NodeName={fields['NodeName']} CPUs={fields['CPUs']} RealMemory={fields['RealMemory']} State=UNKNOWN"


class Cluster:
    def __init__(self, state: Path):
        self.state = state
        self.pids: list[Path] = []
        self.started_munge = False

    def start(self, timeout: float = 60.0) -> None:
        s = self.state
        for d in ("spool/ctld", "spool/d", "log"):
            (s / d).mkdir(parents=True, exist_ok=True)
        host = socket.gethostname().split(".")[0]
        CONF.parent.mkdir(parents=True, exist_ok=True)
        CONF.write_text("\n".join([
            MARK,
            "ClusterName=hbctest",
            f"SlurmctldHost={host}",
            "SlurmUser=root",
            "AuthType=auth/munge",
            "ProctrackType=proctrack/linuxproc",
            "TaskPlugin=task/none",
            "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_Core_Memory",
            "MpiDefault=none",
            "ReturnToService=2",
            "MinJobAge=600",
            "AccountingStorageType=accounting_storage/none",
            "JobAcctGatherType=jobacct_gather/none",
            f"StateSaveLocation={s}/spool/ctld",
            f"SlurmdSpoolDir={s}/spool/d",
            f"SlurmctldPidFile={s}/slurmctld.pid",
            f"SlurmdPidFile={s}/slurmd.pid",
            f"SlurmctldLogFile={s}/log/slurmctld.log",
            f"SlurmdLogFile={s}/log/slurmd.log",
            _node_line(),
            "PartitionName=main Nodes=ALL Default=YES MaxTime=INFINITE State=UP",
            "",
        ]))
        if subprocess.run(["pgrep", "-x", "munged"], capture_output=True).returncode != 0:
            Path("/run/munge").mkdir(parents=True, exist_ok=True)
            shutil.chown("/run/munge", "munge", "munge")
            subprocess.run(["su", "-s", "/bin/sh", "munge", "-c", "/usr/sbin/munged"], check=True)
            self.started_munge = True
        subprocess.run(["slurmctld"], check=True)
        self.pids.append(s / "slurmctld.pid")
        subprocess.run(["slurmd"], check=True)
        self.pids.append(s / "slurmd.pid")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            r = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
            if r.returncode == 0 and r.stdout.strip() == "idle":
                return
            time.sleep(1)
        raise RuntimeError(f"the test cluster's node never came up idle; see {s}/log")

    def stop(self) -> None:
        subprocess.run(["scancel", "--full", "--quiet", "--user", "root"], capture_output=True)
        for pidfile in reversed(self.pids):
            _terminate(_pid(pidfile))
        for name in ("slurmd", "slurmctld"):
            for _ in range(50):
                if subprocess.run(["pgrep", "-x", name], capture_output=True).returncode != 0:
                    break
                time.sleep(0.2)
        if self.started_munge:
            subprocess.run(["pkill", "-x", "munged"], capture_output=True)
        if CONF.exists() and MARK in CONF.read_text():
            CONF.unlink()
