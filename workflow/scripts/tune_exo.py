"""Bayesian optimisation of the exoskeleton's gains (rule tune_exo). The running history
is kept beside the output under a name of its settings, so an interrupted run resumes."""

import hashlib
import json
import shutil
from pathlib import Path

from hbc import bo
from hbc.exo import Exoskeleton
from hbc.exo_tuning import tune
from hbc.push import Push
from hbc.records import atomic_write

p, o = snakemake.params, snakemake.output  # noqa: F821
t = json.loads(p.tuning)
key = hashlib.sha256((p.model + p.tuning + p.settings).encode()).hexdigest()[:12]
running = Path(o.history).with_name(f".bo_history-{key}.parquet")
with open(snakemake.log[0], "a") as log:  # noqa: F821
    rows = tune(
        p.model,
        p.model_path,
        Exoskeleton.from_spec("exoskeleton.device", t["device"]),
        t["bounds"],
        Push.from_spec("exoskeleton.tuning.push", t["push"]) if t["push"] else None,
        t["seeds"],
        t["duration"],
        json.loads(p.settings),
        t["iterations"],
        t["initial"],
        running,
        seed=t["seed"],
        workers=snakemake.threads,  # noqa: F821
        log=log,
        reference=t.get("reference"),
    )
gains = {**t["device"], **bo.best(rows, list(t["bounds"]))}
atomic_write(o.best, lambda tmp: Path(tmp).write_text(json.dumps(gains, indent=2, sort_keys=True)))
atomic_write(o.history, lambda tmp: shutil.copyfile(running, tmp))
