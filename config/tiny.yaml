# A tiny study for tests and a quick look at the workflow (about a minute on 2 cores):
# snakemake --cores 2 --config study=config/tiny.yaml
model: myofullbody
model_path: null
base_seed: 1
duration: 0.06
trials_per_shard: 1
threads_per_trial: 1
settings:
  planner: {particles: 4, top_k: 2, horizon: 0.048, execution: 0.02}
conditions:
  healthy:
    trials: 2
  injured:
    trials: 1
    seed_key: healthy
    muscle_force_scale: {rectus_femoris.left: 0.3}
  exo_off:
    trials: 1
    seed_key: push_test
    push: {times: [0.02], force: 100.0, duration: 0.02}
  exo_on:
    trials: 1
    seed_key: push_test
    push: {times: [0.02], force: 100.0, duration: 0.02}
    exo: optimised
exoskeleton:
  device: {torque_limit: 60.0, kd_t: 20.0}
  bounds: {kp_e: [0, 200], kd_e: [0, 20], kp_t: [0, 400], w: [0, 1]}
  tuning: {iterations: 3, initial: 1, trials: 2, duration: 0.04, workers: 2,
           reference: {kp_e: 0, kd_e: 0, kp_t: 0, w: 0},
           push: {times: [0.01], force: 100.0, duration: 0.02}}
  push_test: {without: exo_off, with: exo_on}
baselines:
  controllers: [hbc, posture, passive, sac, dynsyn]
  trials: 1
  duration: 0.06
  sac: {timesteps: 60, learning_starts: 20, batch_size: 16, episode_seconds: 0.05}
  dynsyn: {seconds: 0.5}

analysis:
  settle_time: 0.0
  com_examples: 2
