"""Body parts and positions at the contact event of falls, quiet and pushed apart, beside
clinical impact sites."""

import polars as pl

from hbc.analysis import figures, statistics
from hbc.model.profile import REGIONS
from hbc.records import database
from hbc.records.tables import file_metadata, write_dataframe
from hbc.study.workflow_script import job_of

snakemake = job_of(globals())

inputs, outputs = snakemake.input, snakemake.output
forward = file_metadata(inputs.frames[0])["forward"]
con = database.connect(inputs.trials, inputs.frames)
counts, positions = statistics.contact_sites(database.run_sql_file(con, inputs.sql), forward)
clinical = pl.read_csv(inputs.clinical).filter(pl.col("quantity") == "probability_of_impact").to_dicts()
floats = ("fall_duration", "contact_force", "contact_force_bw", "impact_velocity_z")
write_dataframe(outputs.data, pl.DataFrame(positions, schema_overrides={c: pl.Float64 for c in floats}))
figures.save(figures.contact_sites(counts, positions, clinical, [r for r in REGIONS if r != "foot"]),
             outputs.png, outputs.pdf)
