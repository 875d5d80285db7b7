# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --workflow-profile cluster/slurm --config study=config/paper.yaml \
#             model_path=/path/to/ms-human-700/mj_fullbody_simple.xml
# Each trial shard is one SLURM job; its cores, memory and minutes come from the rules
# (hbc/study/job_resources.py scales them from measured figures, and a retry asks for more). The short
# analysis rules run together as one job of the group `analysis`.
executor: slurm
jobs: 300                       # SLURM jobs queued or running at once
retries: 2                      # a failed job is resubmitted with attempt × its time and memory
latency-wait: 60                # seconds to wait for outputs to appear on a shared filesystem
keep-going: true                # one failed shard does not stop the others
rerun-incomplete: true
printshellcmds: false
show-failed-logs: true

default-resources:
  mem_mb: 4000
  runtime: 60
  # slurm_account: my_account   # where the cluster requires one
  # slurm_partition: compute

groups:
  # a shard and its muscle_means table: one job (group `shard`, one per shard)
  simulate_shard: shard
  muscle_means: shard
  events: analysis
  posturography: analysis
  stabilogram: analysis
  com_trajectories: analysis
  balance_region: analysis
  contact_sites: analysis
  rectus_femoris: analysis
  emg: analysis
  database: analysis
  exo_bo_figure: analysis
  push_test: analysis
  renders: analysis
  standing_duration: analysis
  sac_training: analysis
  claims: analysis
group-components:
  analysis: 20                  # all analysis jobs in one SLURM job
# one analysis slot: the jobs of the group run one after another on one core (a group's
# parallel jobs would otherwise add up their cores and memory in one request)
resources:
  analysis_slot: 1
set-resources:
  events:
    analysis_slot: 1
  posturography:
    analysis_slot: 1
  stabilogram:
    analysis_slot: 1
  com_trajectories:
    analysis_slot: 1
  balance_region:
    analysis_slot: 1
  contact_sites:
    analysis_slot: 1
  rectus_femoris:
    analysis_slot: 1
  emg:
    analysis_slot: 1
  database:
    analysis_slot: 1
  exo_bo_figure:
    analysis_slot: 1
  push_test:
    analysis_slot: 1
  renders:
    analysis_slot: 1
  standing_duration:
    analysis_slot: 1
  sac_training:
    analysis_slot: 1
  claims:
    analysis_slot: 1

# On a cluster whose partitions cap run time below what a job asks for (the paper config's
# exoskeleton tuning asks for days), cap it; the tuning resumes from its running history:
#   tune_exo:
#     runtime: 2880
