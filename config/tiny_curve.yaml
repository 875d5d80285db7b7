# The push-recovery curve's plumbing in seconds (tests use it):
# snakemake --cores 2 --config study=config/tiny_curve.yaml -- results/tables/push_curve.csv
model: myofullbody
model_path: null
base_seed: 1
duration: 0.3
trials_per_shard: 2
threads_per_trial: 1
settings:
  planner: {particles: 4, top_k: 2, horizon: 0.048, execution: 0.02}
conditions:
  healthy: {trials: 1}
push_curve:
  levels: [{force: 50.0, duration: 0.02}, {force: 3000.0, duration: 0.05}]
  trials: 2
  time: 0.02
  duration: 0.25        # the curve trials' own length; the study's is for its other conditions
  directions: [forward, left]
  devices: [none]
analysis:
  settle_time: 0.0
