# The default study: small enough to finish on a 2-core machine in under an hour
# (`snakemake --cores 2`), large enough that every figure has real data, falls included.
# config/paper.yaml has the paper's scale. Every value is checked against
# workflow/schemas/config.schema.yaml when the workflow starts.

model: myofullbody          # a shipped profile (myofullbody, ms-human-700) or a profile YAML path
model_path: null            # the model's MJCF file; required for ms-human-700
base_seed: 2026             # a trial's seed = hash(base_seed, condition's seed key, trial index)
duration: 5.0               # simulated seconds per trial
trials_per_shard: 4         # trials per job and per Parquet shard
threads_per_trial: 1        # rollout threads of one trial job

# controller/planner/cost settings for every condition (hbc/config.py lists them);
# the model profile's own settings apply first, then these, then a condition's own.
settings: {}

conditions:
  healthy:
    trials: 8
  injured:
    trials: 8
    # left rectus femoris at 30 % of its force capacity: the paper restricts its
    # force-generating capacity (after Unuvar et al. 2023) without giving the factor;
    # 0.3 is a marked loss of function that still leaves the knee extensors working
    muscle_force_scale: {rectus_femoris.left: 0.3}

analysis:
  settle_time: 0.5          # s at the start of a trial left out of standing statistics
  balance_region_mass: 0.5  # the balance region is the smallest region holding this share of frames
  balance_region_bin: 0.002 # m, grid of the CoM density
  com_examples: 3           # standing trials drawn in the CoM trajectory figure (plus one fall)
