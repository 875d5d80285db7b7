# The default study: small enough to finish on a 2-core machine in under an hour
# (`snakemake --cores 2`), large enough that every figure has real data, falls included.
# config/paper.yaml has the paper's scale. Every value is checked against
# workflow/schemas/config.schema.yaml when the workflow starts.

model: myofullbody          # a shipped profile (myofullbody, ms-human-700) or a profile YAML path
model_path: null            # the model's MJCF file; required for ms-human-700
base_seed: 2026             # a trial's seed = hash(base_seed, condition's seed key, trial index)
duration: 5.0               # simulated seconds per trial
trials_per_shard: 2         # trials per job and per Parquet shard
threads_per_trial: 1        # rollout threads of one trial job

# controller/planner/cost settings for every condition (hbc/core/config.py lists them);
# the model profile's own settings apply first, then these, then a condition's own.
settings: {}

conditions:
  healthy:
    trials: 6
  injured:
    trials: 6
    seed_key: healthy         # the healthy trials' seeds: each injured trial is paired with one
    # left rectus femoris at 10 % of its force capacity: the paper restricts its
    # force-generating capacity (after Unuvar et al. 2023) without giving the factor. The
    # controller inverts the muscle it drives, so a weakened muscle delivers the same force
    # until it saturates: in 40 paired 5 s trials (config/claims_myofullbody.yaml) × 0.3
    # never saturated (0 of 40 trials), × 0.1 did in 22 of 40 (5.7 % of controlled steps on
    # average, up to 40 %), so × 0.1 is the mildest factor measured that is an injury at all.
    # Neither changed the balance region, the lean or the right RF force measurably at
    # 29-30 pairs (docs/experiments/injury.md)
    muscle_force_scale: {rectus_femoris.left: 0.1}
  pushed:
    # healthy, pushed at the pelvis three times in seeded horizontal directions, so that
    # a small study has falls for the contact-site figure (measured on MyoFullBody, 0.2 s
    # pushes: at 80 N seeds 1 and 2 stood; 150 N and 250 N felled them at the first push);
    # the push test below adds its own falls
    trials: 2
    push: {times: [1.0, 2.0, 3.0], force: 120.0, duration: 0.2, body: pelvis}
  # the push test: the same seeds and pushes without and with the hip exoskeleton, paired by
  # seed (90 N: at 120 N all 4 fell with and without it; at 90 N about 1 in 4 stands, so 4
  # pairs could not tell devices apart and 12 are the least that say anything)
  exo_off:
    trials: 12
    seed_key: push_test
    push: {times: [1.0, 2.0, 3.0], force: 90.0, duration: 0.2, body: pelvis}
  exo_on:
    trials: 12
    seed_key: push_test
    push: {times: [1.0, 2.0, 3.0], force: 90.0, duration: 0.2, body: pelvis}
    exo: optimised            # the device below with the gains Bayesian optimisation found

# The forward push-recovery curve (hbc/analysis/push_curve.py): one 0.2 s push at the pelvis at 1 s at
# 18, 23 and 28 N.s, without and with the tuned device, the same 10 seeds at every level and
# for both devices, 3 s trials: 60 trials, about 12 minutes of two cores. The levels straddle
# the thresholds measured at these defaults on 20 seeds (20.5 N.s without the device, 21.6
# with it; config/push_curve_myofullbody_defaults.yaml, docs/experiments/pushes-and-device.md). On those seeds'
# first 10 this design places the threshold within ±1.8 N.s and the shift within ±2.5 N.s, so
# it can resolve a shift of about 3.5 N.s (80 % power), not the +1.1 N.s measured at 20 seeds.
push_curve:
  levels:
    - {force: 90.0, duration: 0.2}
    - {force: 115.0, duration: 0.2}
    - {force: 140.0, duration: 0.2}
  trials: 10
  time: 1.0
  duration: 3.0
  directions: [forward]
  devices: [none, optimised]

# The hip exoskeleton (torque motors at both hip-flexion joints, hbc/model/device.py), the search
# box of its gains and their tuning: objective = −cumulative balance cost, the mean over
# `trials` seeded trials (the same seeds for every candidate). Measured (benchmarks/
# tuning_noise.py, docs/experiments/pushes-and-device.md): 5 trials separate the tuned gains from zero torque with a
# signal-to-noise of about 1.2 an evaluation (1.5 with `objective: standing_time`, a
# difference 30 seeds do not resolve). A paired test at 80 % power would need about 40
# (standing time) to 65 (cost) trials an evaluation: a cluster tuning can afford that, this
# study cannot.
exoskeleton:
  device: {torque_limit: 60.0, kd_t: 20.0, tilt_sigma: 0.03, tilt_range: 0.3}
  bounds: {kp_e: [0.0, 200.0], kd_e: [0.0, 20.0], kp_t: [0.0, 400.0], w: [0.0, 1.0]}
  tuning:
    iterations: 5           # the paper ran 600; see config/paper.yaml
    # evaluated first: the zero-torque device, so the history shows what tuning gains over it
    reference: {kp_e: 0.0, kd_e: 0.0, kp_t: 0.0, w: 0.0}
    initial: 2              # quasi-random (Sobol) points after it, before log-EI steps
    trials: 5
    duration: 3.0
    seed: 0
    workers: 2              # trials run in parallel within one tuning job
    push: {times: [1.0, 2.0], force: 90.0, duration: 0.2, body: pelvis}
  push_test: {without: exo_off, with: exo_on}

# Standing duration of HBC against baselines (hbc/study/baselines.py): the same model, cost and
# seeded start states; a trial ends at the limit or 1 s after a fall. The paper's limit is
# 60 s (config/paper.yaml), but one 60 s HBC trial that stands takes about 20 min on a core
# here (1167 s measured), so the default study stops at 10 s. SAC (stable-baselines3) learns
# on the muscle controls (MyoSuite's sigmoid map of its actions) with reward alive bonus − cost
# within `sac.timesteps` decisions (every 10 ms);
# measured 25-50 ms a step here, so the default budget is a few minutes and far short of
# learning to stand (config/paper.yaml: 10⁶ steps, 20 trials). DynSyn (hbc/baselines/dynsyn.py) is SAC
# on muscle groups found from random-motion rollouts, with the same budget and reward. An
# episode ends when a body other than the feet touches the ground (`sac.episode_end:
# body_touch`; `unhealthy` ends it at the CoM leaving the feet, measured and not better, also
# with a bonus of 100 over 8 training seeds). One gradient step a decision (`sac.train_freq`,
# `sac.gradient_steps`: 1, 1); DynSyn's 4 per 80 trains 3x faster and, at this budget, stood
# longer on 7 and 6 of 8 training seeds, not resolved (docs/experiments/learned-baselines.md, "Arm C"). DynSyn's
# whole configuration (with its learning-rate schedule, networks and observation normalisation)
# stood longer than this for SAC on 7 of 8 (p = 0.016) but not for DynSyn (6 of 8, p = 0.086;
# learned-baselines.md, "Arm D"), so the defaults stay.
baselines:
  controllers: [hbc, posture, passive, sac, dynsyn]
  trials: 2
  duration: 10.0
  sac: {timesteps: 4000, episode_seconds: 5.0, learning_starts: 1000, seed: 0}
  dynsyn: {seconds: 20.0}   # of random motion for the groups; 119 groups of MyoFullBody's 416 muscles

analysis:
  settle_time: 0.5          # s at the start of a trial left out of standing statistics
  balance_region_mass: 0.5  # the balance region is the smallest region holding this share of frames
  balance_region_bin: 0.002 # m, grid of the CoM density
  com_examples: 3           # standing trials drawn in the CoM trajectory figure (plus one fall)
