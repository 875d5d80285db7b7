# The exoskeleton on MS-Human-700, the paper's model: two levels of the forward
# push-recovery curve, 15 and 25 N.s (75 and 125 N for 0.2 s at the pelvis at 1 s, either
# side of MyoFullBody's threshold at its defaults), without and with the hip exoskeleton at
# the gains tuned on MyoFullBody (the default study's; MS-Human-700 has no tuning of its own
# here), the same 5 seeds at both levels and for both devices, the profile's defaults (24
# particles, 2 ms rollouts, welded rollout arms, λ = 0.1): 20 trials of 3 s, about 50
# CPU-minutes.
# snakemake --cores 2 --config study=config/push_curve_ms-human-700.yaml \
#   model_path=/path/to/ms-human-700/mj_fullbody_simple.xml -- results/tables/push_curve.csv
model: ms-human-700
model_path: null
base_seed: 2026
duration: 3.0
trials_per_shard: 1
threads_per_trial: 1
# as measured (docs/experiments/pushes-and-device.md): the profile's defaults before it moved to a 0.6 s horizon with a
# terminal term, 0.12 s execution and λ = 3 and took the heading and stance terms; drop these
# to run at the profile's defaults
settings:
  planner: {horizon: 0.8, terminal_time: 0.0, execution: 0.1, temperature: 0.1}
  cost: {heading: 0, stance: 0}
conditions:
  healthy: {trials: 1}
push_curve:
  levels:
    - {force: 75.0, duration: 0.2}
    - {force: 125.0, duration: 0.2}
  trials: 5
  time: 1.0
  directions: [forward]
  devices: [none, fixed]
  exo: {kp_e: 118.504798412323, kd_e: 9.502143859863281, kp_t: 197.79168367385864, w: 0.3138517439365387,
        kd_t: 20.0, torque_limit: 60.0, tilt_sigma: 0.03, tilt_range: 0.3}
analysis:
  settle_time: 0.5
