# The paper's scale: 2,800 healthy and 1,280 injured trials of 5 s on MS-Human-700.
#   snakemake --cores 16 --config study=config/paper.yaml model_path=/path/to/mj_fullbody_simple.xml
# (or set HBC_MS_HUMAN_700); on SLURM add --workflow-profile cluster/slurm. `study=`: this
# file replaces config/config.yaml instead of being merged over it.
# On 2 cores this is weeks of compute (2-5 CPU-minutes per MS-Human-700 trial of 5 s);
# see README, "Running at scale".

model: ms-human-700
model_path: null
base_seed: 2026
duration: 5.0
trials_per_shard: 20        # 140 + 64 + 2 × 10 shard jobs
threads_per_trial: 1

settings: {}

conditions:
  healthy:
    trials: 2800
  injured:
    trials: 1280
    seed_key: healthy          # paired with the first 1,280 healthy trials by seed
    muscle_force_scale: {rectus_femoris.left: 0.1}   # the default study's injury (config/config.yaml)

  exo_off:
    trials: 200
    seed_key: push_test
    push: {times: [1.0, 2.0, 3.0], force: 120.0, duration: 0.2, body: pelvis}
  exo_on:
    trials: 200
    seed_key: push_test
    push: {times: [1.0, 2.0, 3.0], force: 120.0, duration: 0.2, body: pelvis}
    exo: optimised

# Push-recovery curves (hbc/analysis/push_curve.py): one push at 1 s per trial at each of 5 impulses,
# forward, backward and to the left, without and with the tuned exoskeleton, 40 seeds that
# every level and both devices share: 1,200 trials. The levels span the forward thresholds
# measured so far: on MS-Human-700 between 15 and 25 N.s (5 seeds, config/
# push_curve_ms-human-700.yaml), on MyoFullBody 20.5 N.s forward and 24.9 N.s to the left
# (20 seeds; docs/experiments/pushes-and-device.md). 40 seeds a level is about what a shift of 2 N.s needs.
push_curve:
  levels:
    - {force: 40.0, duration: 0.2}
    - {force: 70.0, duration: 0.2}
    - {force: 100.0, duration: 0.2}
    - {force: 130.0, duration: 0.2}
    - {force: 160.0, duration: 0.2}
  trials: 40
  time: 1.0
  directions: [forward, backward, left]
  devices: [none, optimised]

exoskeleton:
  device: {torque_limit: 60.0, kd_t: 20.0, tilt_sigma: 0.03, tilt_range: 0.3}
  bounds: {kp_e: [0.0, 200.0], kd_e: [0.0, 20.0], kp_t: [0.0, 400.0], w: [0.0, 1.0]}
  # Tuning that can tell devices apart: 40 trials an evaluation, scored by their mean standing
  # time. Measured on MyoFullBody (benchmarks/tuning_noise.py, docs/experiments/pushes-and-device.md): the tuned
  # gains against zero torque give a signal-to-noise of 1.5 per 5-trial evaluation with the
  # standing time, 1.2 with the cost; a paired test at 80 % power needs about 40 trials with
  # the standing time and 65 with the cost. The standing time's edge (1.31× per trial,
  # [0.82, 1.56]) is not resolved; it is chosen here because it needs fewer trials. Eight
  # candidates a step (qLogNEI) share the node's workers. 600 × 40 trials of 5 s is about
  # 800-2,000 CPU-hours on MS-Human-700.
  tuning:
    iterations: 600         # as in the paper
    reference: {kp_e: 0.0, kd_e: 0.0, kp_t: 0.0, w: 0.0}   # the zero-torque device first
    initial: 16             # Sobol points: two batches of 8
    trials: 40
    duration: 5.0
    seed: 0
    workers: 16
    batch: 8
    objective: standing_time
    push: {times: [1.0, 2.0, 3.0], force: 120.0, duration: 0.2, body: pelvis}
  push_test: {without: exo_off, with: exo_on}

# standing duration against baselines, to the paper's 60 s limit
baselines:
  controllers: [hbc, posture, passive, sac, dynsyn]
  trials: 20
  duration: 60.0
  # DynSyn's update ratio (4 gradient steps per 80 decisions, its public full-body
  # configuration; the paper trained with DynSyn's code): about 13 ms a decision here
  # instead of 50 at stable-baselines3's 1 a decision (docs/experiments/learned-baselines.md, "Arm C"). The rest of
  # that configuration (learning rate 1e-3 falling linearly, [512, 300] networks, normalised
  # observations: sac.learning_rate, learning_rate_schedule, net_arch, normalize_observations)
  # stood no measurably longer than the ratio alone over 8 training seeds (learned-baselines.md, "Arm D"), so it
  # stays at stable-baselines3's defaults
  sac: {timesteps: 1000000, episode_seconds: 10.0, learning_starts: 10000, seed: 0,  # DynSyn's budget too
        train_freq: 80, gradient_steps: 4}
  dynsyn: {seconds: 20.0}

analysis:
  settle_time: 0.5
  balance_region_mass: 0.5
  balance_region_bin: 0.002
  com_examples: 3
