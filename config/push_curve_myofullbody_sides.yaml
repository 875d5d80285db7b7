# The push-recovery curve backward and sideways (to the body's left) on MyoFullBody,
# beside the forward one of config/push_curve_myofullbody.yaml: the same device and gains, the
# same planner settings, its first 10 seeds (the seed key and base seed are the same), one
# 0.2 s push at the pelvis at 1 s at four forces from 25 to 100 N (5 to 20 N.s), chosen lower
# than the forward levels on a guess (the CoM nearer the heels than the toes) that the
# backward trials disproved: 160 trials of 3 s, about 50 minutes of two cores.
# snakemake --cores 2 --config study=config/push_curve_myofullbody_sides.yaml -- results/tables/push_curve.csv
# Measured (docs/experiments/pushes-and-device.md): backward, 38 and 39 of 40 stood, below the threshold (no fit);
# left, threshold 20.2 N.s without the device, shift +4.1 N.s [-8.0, +16.3] with it.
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
    - {force: 25.0, duration: 0.2}
    - {force: 50.0, duration: 0.2}
    - {force: 75.0, duration: 0.2}
    - {force: 100.0, duration: 0.2}
  trials: 10
  time: 1.0
  directions: [backward, left]
  devices: [none, fixed]
  exo: {kp_e: 118.504798412323, kd_e: 9.502143859863281, kp_t: 197.79168367385864, w: 0.3138517439365387,
        kd_t: 20.0, torque_limit: 60.0, tilt_sigma: 0.03, tilt_range: 0.3}
analysis:
  settle_time: 0.5
