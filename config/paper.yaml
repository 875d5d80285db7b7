# The paper's scale: 2,800 healthy and 1,280 injured trials of 5 s on MS-Human-700.
#   snakemake --cores 16 --configfile config/paper.yaml --config model_path=/path/to/mj_fullbody_simple.xml
# (or set HBC_MS_HUMAN_700). A file given with --configfile is merged over
# config/config.yaml, so every key is spelled out here.
# On 2 cores this is weeks of compute (about 6 CPU-minutes per MS-Human-700 trial);
# see README, "Running at scale".

model: ms-human-700
model_path: null
base_seed: 2026
duration: 5.0
trials_per_shard: 20        # 140 + 64 shard jobs
threads_per_trial: 1

settings: {}

conditions:
  healthy:
    trials: 2800
  injured:
    trials: 1280
    muscle_force_scale: {rectus_femoris.left: 0.3}

analysis:
  settle_time: 0.5
  balance_region_mass: 0.5
  balance_region_bin: 0.002
  com_examples: 3
