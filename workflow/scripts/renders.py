"""Pictures rendered from recorded trials: a fall with its CoM ground trail, the injured
muscle on the body, the hip exoskeleton on the body (rule renders)."""

import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # before MuJoCo is first imported

from hbc.analysis.render import load_trial_from, picked_view, render
from hbc.model.build import build
from hbc.records.database import connect
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())
inputs, outputs, params = snakemake.input, snakemake.output, snakemake.params
con = connect(inputs.trials, inputs.frames)
for name, pick in params.picks.items():
    trial = load_trial_from(con, Path(pick["sql"]).read_text(), pick["params"])
    model, profile, _ = build(trial.row["model"], params.model_path)
    view, at = picked_view(trial, pick)
    render(trial, model, profile, outputs[name], view, at=at, log=sys.stderr)
    print(f"{name}: {trial.row['trial_id']} at {at if at is not None else 'the end'} -> {outputs[name]}",
          file=sys.stderr)
