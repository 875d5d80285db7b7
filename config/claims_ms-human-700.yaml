# The paper's injury findings on the paper's model: 20 healthy trials and, on the
# same 20 seeds, the left rectus femoris at 0.1 of its force capacity (the default injury),
# each injured trial paired with the healthy trial of its seed. A 5 s MS-Human-700 trial
# takes about 250 CPU seconds here (24 particles, 2 ms rollouts, welded arms), so about 170
# CPU-minutes.
# snakemake --cores 2 --config study=config/claims_ms-human-700.yaml \
#   model_path=/path/to/ms-human-700/mj_fullbody_simple.xml -- results/tables/claims.csv
model: ms-human-700
model_path: null
base_seed: 2026
duration: 5.0
trials_per_shard: 2
threads_per_trial: 1
# as measured (docs/experiments/claims.md): the profile's defaults before it moved to a 0.6 s horizon with a
# terminal term, 0.12 s execution and λ = 3 and took the heading and stance terms; drop these
# to run at the profile's defaults
settings:
  planner: {horizon: 0.8, terminal_time: 0.0, execution: 0.1, temperature: 0.1}
  cost: {heading: 0, stance: 0}
conditions:
  healthy: {trials: 20}
  injured: {trials: 20, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.1}}
analysis:
  settle_time: 0.5
  com_examples: 2
