# A measured push-recovery curve on MyoFullBody: one 0.2 s push at the pelvis at
# 1 s, forward (the body's own forward), at four forces, without and with the exoskeleton at
# the gains the default study's tuning found (results/exo/best_gains.json of the default
# study run on 2026-12-14), the same 20 seeds at every level and for both devices: 160 trials
# of 3 s, about 80 CPU-minutes. The levels were picked after single forward pushes of 100 N
# and 140 N felled 2 of 2 seeds each (first guesses, stopped), to span the threshold.
# snakemake --cores 2 --config study=config/push_curve_myofullbody.yaml -- results/tables/push_curve.csv
model: myofullbody
model_path: null
base_seed: 2026
duration: 3.0
trials_per_shard: 2
threads_per_trial: 1
# as measured (docs/experiments/pushes-and-device.md, "A measured push-recovery curve"): before
# MyoFullBody's profile moved to a 0.6 s horizon with a
# terminal term, its heading and stance terms and λ = 1; drop these to run the curve at
# the profile's defaults
settings:
  planner: {horizon: 0.8, terminal_time: 0.0, temperature: 0.1}
  cost: {heading: 0, stance: 0}
conditions:
  healthy: {trials: 1}
push_curve:
  levels:
    - {force: 40.0, duration: 0.2}
    - {force: 65.0, duration: 0.2}
    - {force: 90.0, duration: 0.2}
    - {force: 115.0, duration: 0.2}
  trials: 20
  time: 1.0
  directions: [forward]
  devices: [none, fixed]
  exo: {kp_e: 118.504798412323, kd_e: 9.502143859863281, kp_t: 197.79168367385864, w: 0.3138517439365387,
        kd_t: 20.0, torque_limit: 60.0, tilt_sigma: 0.03, tilt_range: 0.3}
analysis:
  settle_time: 0.5
