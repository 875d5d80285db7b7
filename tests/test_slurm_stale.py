"""An interrupted SLURM test leaves its daemons running; the next run takes them down instead
of skipping, and never touches a configuration that is not the test's own."""

import signal
import subprocess
import sys

from slurm_cluster import MARK, stop_stale_cluster


def _daemon(tmp_path, name):
    proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    (tmp_path / f"{name}.pid").write_text(f"{proc.pid}\n")
    return proc


def _conf(tmp_path, first_line):
    conf = tmp_path / "slurm.conf"
    conf.write_text("\n".join([first_line, "ClusterName=hbctest",
                               f"SlurmctldPidFile={tmp_path}/slurmctld.pid",
                               f"SlurmdPidFile={tmp_path}/slurmd.pid", ""]))
    return conf


def test_a_left_behind_test_cluster_is_taken_down(tmp_path):
    ctld, d = _daemon(tmp_path, "slurmctld"), _daemon(tmp_path, "slurmd")
    conf = _conf(tmp_path, MARK)
    try:
        assert stop_stale_cluster(conf, wait=5)
        assert ctld.wait(timeout=5) == -signal.SIGTERM
        assert d.wait(timeout=5) == -signal.SIGTERM
        assert not conf.exists()
    finally:
        ctld.kill(), d.kill()


def test_a_real_configuration_is_left_alone(tmp_path):
    ctld = _daemon(tmp_path, "slurmctld")
    conf = _conf(tmp_path, "# a site's own slurm.conf")
    try:
        assert not stop_stale_cluster(conf, wait=0.5)
        assert ctld.poll() is None
        assert conf.exists()
        assert not stop_stale_cluster(tmp_path / "absent.conf")
    finally:
        ctld.kill()
