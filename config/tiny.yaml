# A tiny study for tests and a quick look at the workflow (about a minute on 2 cores):
# snakemake --cores 2 --configfile config/tiny.yaml
model: myofullbody
model_path: null
base_seed: 1
duration: 0.06
trials_per_shard: 1
threads_per_trial: 1
settings:
  planner: {particles: 4, top_k: 2, horizon: 0.05, execution: 0.02}
conditions:
  healthy:
    trials: 2
  injured:
    trials: 1
    muscle_force_scale: {rectus_femoris.left: 0.3}
analysis:
  settle_time: 0.0
  com_examples: 2
