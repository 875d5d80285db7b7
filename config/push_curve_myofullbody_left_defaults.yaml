# The push-recovery curve to the body's left at MyoFullBody's defaults of 2026-12-18, beside
# the forward one of config/push_curve_myofullbody_defaults.yaml: the profile's planner and
# cost terms, the same device, gains, seed key and base seed, 20 seeds, one 0.2 s push at the
# pelvis at 1 s at three forces from 75 to 125 N (15 to 25 N.s, around the 20 N.s that the
# left curve at the older settings found): 120 trials of 3 s, about 40 minutes of two cores.
# snakemake --cores 2 --config study=config/push_curve_myofullbody_left_defaults.yaml -- results/tables/push_curve.csv
model: myofullbody
model_path: null
base_seed: 2026
duration: 3.0
trials_per_shard: 2
threads_per_trial: 1
conditions:
  healthy: {trials: 1}
push_curve:
  levels:
    - {force: 75.0, duration: 0.2}
    - {force: 100.0, duration: 0.2}
    - {force: 125.0, duration: 0.2}
  trials: 20
  time: 1.0
  directions: [left]
  devices: [none, fixed]
  exo: {kp_e: 118.504798412323, kd_e: 9.502143859863281, kp_t: 197.79168367385864, w: 0.3138517439365387,
        kd_t: 20.0, torque_limit: 60.0, tilt_sigma: 0.03, tilt_range: 0.3}
analysis:
  settle_time: 0.5
