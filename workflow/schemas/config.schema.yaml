$schema: "https://json-schema.org/draft/2020-12/schema"
description: hbc study configuration (config/config.yaml). Types and structure only; every number's range is checked by hbc where it is read (hbc/core/limits.py, README "Limits")
type: object
additionalProperties: false
required: [model, base_seed, duration, trials_per_shard, conditions]
properties:
  model:
    type: string
    description: shipped profile name or a profile YAML path
  model_path:
    type: [string, "null"]
    default: null
  study:
    type: string
    description: the study's config file, read in place of config/config.yaml (--config study=FILE)
  base_seed:
    type: integer
  duration:
    type: number
  trials_per_shard:
    type: integer
  threads_per_trial:
    type: integer
    default: 1
  settings:
    type: object
    default: {}
    description: controller/planner/cost settings (hbc/core/config.py), checked again by hbc
  conditions:
    type: object
    minProperties: 1
    propertyNames:
      pattern: "^[A-Za-z0-9_-]+$"
    additionalProperties:
      type: object
      additionalProperties: false
      required: [trials]
      properties:
        trials:
          type: integer
        seed_key:
          type: string
          description: trials of conditions with the same key share seeds (default the name)
        duration:
          type: number
          description: simulated seconds of this condition's trials (default the study's duration)
        muscle_force_scale:
          type: object
          additionalProperties:
            type: number
        push:
          type: object
          description: seeded horizontal pushes (hbc/model/push.py)
          additionalProperties: false
          required: [times, force, duration]
          properties:
            times:
              type: array
              items: {type: number}
            force: {type: number}
            duration: {type: number}
            body: {type: string}
            direction:
              description: random (seeded, world frame), or relative to where the body faces
              enum: [random, forward, backward, left, right]
        exo:
          description: the hip exoskeleton, "optimised" (the tuned gains) or its settings (hbc/model/device.py)
          oneOf:
            - {type: string, enum: [optimised]}
            - {type: object}
        settings:
          type: object
  push_curve:
    type: object
    additionalProperties: false
    required: [levels, trials]
    description: push-recovery curves (hbc/analysis/push_curve.py), one condition per level, direction and device, all on the same seeds
    properties:
      levels:
        type: array
        minItems: 2
        items:
          type: object
          additionalProperties: false
          required: [force, duration]
          properties:
            force: {type: number}
            duration: {type: number}
      trials: {type: integer}
      time: {type: number, default: 1.0}
      duration:
        type: number
        description: simulated seconds of a curve trial (default the study's duration)
      body: {type: string, default: pelvis}
      directions:
        type: array
        minItems: 1
        default: [random]
        items: {enum: [random, forward, backward, left, right]}
      devices:
        type: array
        minItems: 1
        default: [none]
        items: {enum: [none, optimised, fixed]}
      exo:
        type: object
        description: the gains and settings of the `fixed` device (hbc/model/device.py), e.g. a tuning's best_gains.json
  baselines:
    type: object
    additionalProperties: false
    required: [controllers, trials, duration]
    description: standing duration of HBC against baseline controllers (hbc/study/baselines.py)
    properties:
      controllers:
        type: array
        minItems: 1
        # names of hbc/study/registry.py's CONTROLLERS registry, checked by hbc.study.design.check_study
        items: {type: string}
      trials: {type: integer}
      duration: {type: number}
      sac:
        type: object
        description: SAC's training budget and settings (hbc/baselines/sac.py SacSettings); DynSyn trains on the same
      dynsyn:
        type: object
        description: DynSyn's muscle groups and weights (hbc/baselines/dynsyn.py DynSynSettings)
  exoskeleton:
    type: object
    additionalProperties: false
    required: [bounds, tuning, push_test]
    properties:
      device:
        type: object
        description: torque_limit, kd_t, tilt_sigma, tilt_range and any fixed gains (hbc/model/device.py)
      bounds:
        type: object
        description: gain -> [low, high], the box Bayesian optimisation searches
        additionalProperties:
          type: array
          items: {type: number}
          minItems: 2
          maxItems: 2
      tuning:
        type: object
        additionalProperties: false
        required: [iterations, initial, trials, duration]
        properties:
          iterations: {type: integer}
          initial: {type: integer}
          trials: {type: integer}
          duration: {type: number}
          seed: {type: integer, default: 0}
          workers: {type: integer, default: 2}
          objective:
            enum: [cost, standing_time]
            description: a candidate's score, −(mean cumulative balance cost) or the mean standing time (hbc/tuning/exo.py)
          batch:
            type: integer
            description: candidates per BO step, proposed together by qLogNoisyExpectedImprovement and evaluated at once (1 = sequential log-EI)
          push:
            type: [object, "null"]
          reference:
            type: [object, "null"]
            description: gains evaluated before the search (every bound's parameter), e.g. the zero-torque device
            additionalProperties: {type: number}
      push_test:
        type: object
        additionalProperties: false
        required: [without, with]
        properties:
          without: {type: string}
          with: {type: string}
  analysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      reference_condition:
        type: string
        description: the condition others are compared with (default healthy, else the first)
      quiet_conditions:
        type: array
        items: {type: string}
        description: conditions of the balance region and muscle figures (default those without pushes)
      settle_time:
        type: number
        default: 0.5
      balance_region_mass:
        type: number
        default: 0.5
      balance_region_bin:
        type: number
        default: 0.002
      com_examples:
        type: integer
        default: 3
