"""SAC's settings (the study config's baselines.sac), checked once where they are parsed."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from hbc.core.errors import ConfigError
from hbc.core.limits import check_range

SAC_RANGES = {"timesteps": "decisions", "learning_starts": "decisions", "buffer_size": "buffer_size",
              "batch_size": "batch_size", "train_freq": "decisions", "gradient_steps": "gradient_steps",
              "seed": "seed", "learning_rate": "learning_rate", "alive_bonus": "bonus",
              "action_period": "horizon", "episode_seconds": "duration", "healthy_com_height": "share"}


ACTION_MAPS = ("linear", "sigmoid")


EPISODE_ENDS = ("body_touch", "unhealthy")


LEARNING_RATE_SCHEDULES = ("constant", "linear")


CHOICES = {"action_map": ACTION_MAPS, "episode_end": EPISODE_ENDS, "learning_rate_schedule": LEARNING_RATE_SCHEDULES}


@dataclass(frozen=True)
class SacSettings:
    timesteps: int = 20000  # policy decisions in training (the budget)
    action_period: float = 0.01  # s between decisions
    episode_seconds: float = 5.0
    learning_starts: int = 1000
    buffer_size: int = 100_000
    batch_size: int = 256
    learning_rate: float = 3e-4
    # gradient steps after every train_freq decisions (after learning_starts); 1 and 1 is
    # stable-baselines3's default, one step a decision. DynSyn's full-body configurations (its
    # public code, which the paper's RL training used) take 4 steps per step of 80 parallel
    # environments, 1 per 20 decisions: train_freq 80, gradient_steps 4 here, with one
    # environment. A gradient step costs about 40 ms on a core, a decision's physics about 7 ms
    train_freq: int = 1
    gradient_steps: int = 1
    seed: int = 0
    # per decision while the episode lasts; above almost every standing step's cost: in the
    # 40-pair study's 100 standing MyoFullBody trials under HBC the cost of a frame after 0.5 s
    # was 10.7-12.0 (median), 19.4-22.3 (99th percentile), at most 34.2 (docs/experiments/learned-baselines.md), and a
    # falling body's rises past 50 within 0.3 s
    alive_bonus: float = 30.0
    # how an action in [−1, 1] becomes a muscle control: `sigmoid`, u = 1 / (1 + exp(−5 (a −
    # 0.5))), MyoSuite's normalisation that DynSyn's code uses, a ≈ 0 giving 0.08; `linear`, u =
    # (a + 1) / 2, so an untrained policy (a ≈ 0) drives every muscle at half activation. At the
    # default study's budget, on 20 seeds, sigmoid made DynSyn stand 0.58 s (median) instead of
    # 0.11 s (groups built before the root-hold fix; 0.23 s after it) and left SAC at 0.06-0.07 s
    # (docs/experiments/learned-baselines.md)
    action_map: str = "sigmoid"
    # when an episode ends besides its time limit: `body_touch`, at a body other than the feet
    # touching the ground or the CoM sinking below half its start height; `unhealthy`, also
    # when the CoM leaves the feet's support polygon (the hull of every heel and toe point, in
    # contact or not) or sinks below healthy_com_height × its start height, as Gymnasium's
    # Humanoid ends an episode when its torso leaves healthy_z_range, so that a fall's costly
    # stretch (a collapsing body's cost passes the bonus at about 0.96 of its start height)
    # does not make the shortest episode the best paid. Measured with the paper config's
    # settings, one training each (docs/experiments/learned-baselines.md, "the learned baselines' episode end"):
    # `unhealthy` stood SAC shorter at 20,000 and 50,000 decisions and DynSyn shorter at
    # 20,000, longer at 50,000; with a bonus of 100 at the default budget, over 8 training
    # seeds, neither agent measurably longer (docs/experiments/learned-baselines.md, "The two episode ends"). So the
    # default stays
    episode_end: str = "body_touch"
    # of the start CoM height; HBC's MyoFullBody trials that stood their pushes kept 0.975 or
    # more (the push curve's 56 standing trials)
    healthy_com_height: float = 0.9
    # DynSyn's full-body configurations, for its SAC and DynSyn agents alike, train with a
    # learning rate falling linearly to 0 over the budget from 1e-3, networks of [512, 300] and
    # observations normalised by their running mean and spread, clipped at ±10
    # (stable-baselines3's VecNormalize). Here by default stable-baselines3's: a constant rate,
    # [256, 256], raw observations
    learning_rate_schedule: str = "constant"  # or `linear`: learning_rate × the budget's share left
    net_arch: tuple[int, ...] = (256, 256)  # hidden layers of the actor and of each critic
    normalize_observations: bool = False

    @classmethod
    def from_spec(cls, spec: dict | None) -> "SacSettings":
        spec = dict(spec or {})
        known = {f.name: f.type for f in dataclasses.fields(cls)}
        for k, v in spec.items():
            if k not in known:
                raise ConfigError(f"unknown config key baselines.sac.{k} (known: {', '.join(sorted(known))})")
            if k in CHOICES:
                if v not in CHOICES[k]:
                    raise ConfigError(f"bad config value baselines.sac.{k}={v!r}: expected one of "
                                      f"{', '.join(CHOICES[k])}")
                continue
            if k == "normalize_observations":
                if not isinstance(v, bool):
                    raise ConfigError(f"bad config value baselines.sac.{k}={v!r}: expected true or false")
                continue
            if k == "net_arch":
                if (not isinstance(v, (list, tuple)) or not v
                        or not all(isinstance(n, int) and not isinstance(n, bool) and n > 0 for n in v)):
                    raise ConfigError(f"bad config value baselines.sac.net_arch={v!r}: expected a list of "
                                      "layer widths, positive whole numbers")
                continue
            zero_ok = k in ("seed", "alive_bonus")  # a bonus of 0: the reward −cost alone
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 or (v == 0 and not zero_ok):
                raise ConfigError(f"bad config value baselines.sac.{k}={v!r}: expected a "
                                  f"{'non-negative' if zero_ok else 'positive'} number")
            if k == "healthy_com_height" and v > 1:
                raise ConfigError(f"bad config value baselines.sac.healthy_com_height={v!r}: expected a share of "
                                  "the start CoM height, in (0, 1]")
        ints = {"timesteps", "learning_starts", "buffer_size", "batch_size", "seed", "train_freq", "gradient_steps"}
        for k in ints & spec.keys():
            if not math.isfinite(spec[k]) or spec[k] != int(spec[k]):
                raise ConfigError(f"bad config value baselines.sac.{k}={spec[k]!r}: expected a whole number")
        for k, v in spec.items():  # every number finite and in its range (hbc/core/limits.py)
            if k in SAC_RANGES:
                check_range(f"baselines.sac.{k}", v, SAC_RANGES[k], label="bad config value")
            elif k == "net_arch":
                for width in v:
                    check_range("baselines.sac.net_arch", width, "layer_width", label="bad config value")
        as_is = set(CHOICES) | {"normalize_observations"}
        return cls(**{k: v if k in as_is else tuple(v) if k == "net_arch" else int(v) if k in ints else float(v)
                      for k, v in spec.items()})
