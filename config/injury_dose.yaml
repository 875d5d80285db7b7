# Dose-response of the left rectus femoris injury: the force capacity factor, and
# whether the low-level controller knows of it (inverts the weakened muscle) or not (inverts
# the healthy one, so the body under-delivers and the planner must make up for it). Every
# condition has the healthy trials' seeds, so each weakened trial is paired with a healthy one.
# snakemake --cores 2 --config study=config/injury_dose.yaml results/tables/claims.csv
model: myofullbody
model_path: null
base_seed: 2026
duration: 3.0
trials_per_shard: 2
threads_per_trial: 1
settings: {}
conditions:
  healthy: {trials: 4}
  rf30_known: {trials: 4, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.3}}
  rf30_blind: {trials: 4, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.3},
               settings: {controller: {knows_injury: false}}}
  rf10_known: {trials: 4, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.1}}
  rf10_blind: {trials: 4, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.1},
               settings: {controller: {knows_injury: false}}}
  rf3_known: {trials: 4, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.03}}
  rf3_blind: {trials: 4, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.03},
              settings: {controller: {knows_injury: false}}}
  rf0_known: {trials: 4, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.0}}
  rf0_blind: {trials: 4, seed_key: healthy, muscle_force_scale: {rectus_femoris.left: 0.0},
              settings: {controller: {knows_injury: false}}}
analysis:
  settle_time: 0.5
  com_examples: 2
