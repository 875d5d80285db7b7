# The push-recovery curve backward at higher levels, beside
# config/push_curve_myofullbody_sides.yaml, whose backward pushes of 5-20 N.s felled almost
# nobody: the same device, gains, planner settings and first 10 seeds, one 0.2 s push at the
# pelvis at 1 s at 120-240 N (24-48 N.s). 80 trials of 3 s, 35 minutes of two cores.
# snakemake --cores 2 --config study=config/push_curve_myofullbody_backward.yaml -- results/tables/push_curve.csv
# Measured (docs/experiments/pushes-and-device.md): threshold 26.2 N.s [23.3, 29.1] without the device, shift
# +0.7 N.s [-3.7, +5.1] with it (p = 0.85); paired by seed it saved 4 trials and lost 3.
model: myofullbody
model_path: null
base_seed: 2026
duration: 3.0
trials_per_shard: 2
threads_per_trial: 1
# as measured: the settings of the forward curve (before the 0.6 s horizon, the heading
# and stance terms and λ = 1)
settings:
  planner: {horizon: 0.8, terminal_time: 0.0, temperature: 0.1}
  cost: {heading: 0, stance: 0}
conditions:
  healthy: {trials: 1}
push_curve:
  levels:
    - {force: 120.0, duration: 0.2}
    - {force: 160.0, duration: 0.2}
    - {force: 200.0, duration: 0.2}
    - {force: 240.0, duration: 0.2}
  trials: 10
  time: 1.0
  directions: [backward]
  devices: [none, fixed]
  exo: {kp_e: 118.504798412323, kd_e: 9.502143859863281, kp_t: 197.79168367385864, w: 0.3138517439365387,
        kd_t: 20.0, torque_limit: 60.0, tilt_sigma: 0.03, tilt_range: 0.3}
analysis:
  settle_time: 0.5
