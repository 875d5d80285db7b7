# The forward push-recovery curve at MyoFullBody's defaults of 2026-12-18: the profile's
# planner (0.6 s horizon + 0.2 s terminal term, λ = 3) and its heading and stance terms,
# where config/push_curve_myofullbody.yaml pinned the settings it was measured under. The
# same device and gains (the default study's tuning found them again at these defaults), the
# same seed key and base seed, one 0.2 s push at the pelvis at 1 s at four forces from 65 to
# 140 N (13 to 28 N.s), 20 seeds: 160 trials of 3 s, about 45 minutes of two cores. (A first
# pass on the first 10 seeds also pushed at 165 N, 33 N.s: all 20 trials fell, as at 28 N.s.)
# snakemake --cores 2 --config study=config/push_curve_myofullbody_defaults.yaml -- results/tables/push_curve.csv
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
    - {force: 65.0, duration: 0.2}
    - {force: 90.0, duration: 0.2}
    - {force: 115.0, duration: 0.2}
    - {force: 140.0, duration: 0.2}
  trials: 20
  time: 1.0
  directions: [forward]
  devices: [none, fixed]
  exo: {kp_e: 118.504798412323, kd_e: 9.502143859863281, kp_t: 197.79168367385864, w: 0.3138517439365387,
        kd_t: 20.0, torque_limit: 60.0, tilt_sigma: 0.03, tilt_range: 0.3}
analysis:
  settle_time: 0.5
