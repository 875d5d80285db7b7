# The paper's injury findings at an n that can say something: 40 healthy trials
# and, on the same 40 seeds, the left rectus femoris at 0.3 (the default study's injury) and
# at 0.1 of its force capacity (the mildest factor that bound in config/injury_dose.yaml),
# each paired with the healthy trial of its seed. About 110 CPU-minutes on MyoFullBody.
# snakemake --cores 2 --config study=config/claims_myofullbody.yaml -- results/tables/claims.csv
model: myofullbody
model_path: null
base_seed: 2026
duration: 5.0
trials_per_shard: 4
threads_per_trial: 1
settings: {}
conditions:
  healthy: {trials: 40}
  injured: {trials: 40, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.3}}
  injured_rf10: {trials: 40, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.1}}
analysis:
  settle_time: 0.5
  com_examples: 2
