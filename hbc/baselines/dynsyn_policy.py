"""DynSyn's policy on stable-baselines3's SAC (hbc/baselines/dynsyn.py has the method and the groups)."""

from __future__ import annotations

import numpy as np
import torch as th
from stable_baselines3 import SAC
from stable_baselines3.common.distributions import SquashedDiagGaussianDistribution
from stable_baselines3.sac.policies import LOG_STD_MAX, LOG_STD_MIN, Actor, SACPolicy
from torch import nn

from hbc.core.errors import ConfigError


class DynSynActor(Actor):
    """SAC's actor on the groups: one squashed Gaussian control per group, expanded to every
    muscle with the state-dependent weights."""

    def __init__(self, *args, groups: list[list[int]], weight_log_std: float = 0.5, **kwargs):
        super().__init__(*args, **kwargs)
        if self.use_sde:
            raise ConfigError("DynSyn does not support gSDE")
        muscles = sum(len(g) for g in groups)
        group_of = np.empty(muscles, int)
        for k, g in enumerate(groups):
            group_of[g] = k
        weighted = [i for g in groups for i in g[1:]]  # a group's first muscle takes its control as it is
        last = self.net_arch[-1] if self.net_arch else self.features_dim
        self.groups, self.weight_log_std = groups, weight_log_std
        self.action_dist = SquashedDiagGaussianDistribution(len(groups))
        self.mu = nn.Linear(last, len(groups))
        self.log_std = nn.Linear(last, len(groups))
        self.weight_mu = nn.Linear(last, len(weighted))
        self.weight_dist = SquashedDiagGaussianDistribution(len(weighted))
        self.register_buffer("group_of", th.as_tensor(group_of))
        self.register_buffer("weighted", th.as_tensor(weighted, dtype=th.long))
        self.register_buffer("weight_amp", th.tensor(0.0))  # saved with the policy, so evaluation uses training's

    def _get_constructor_parameters(self):
        return {**super()._get_constructor_parameters(), "groups": self.groups, "weight_log_std": self.weight_log_std}

    def _group_params(self, obs):
        latent = self.latent_pi(self.extract_features(obs, self.features_extractor))
        return self.mu(latent), th.clamp(self.log_std(latent), LOG_STD_MIN, LOG_STD_MAX), latent

    def _muscle_controls(self, group_action, latent, deterministic: bool):
        w = self.weight_dist.actions_from_params(self.weight_mu(latent), th.tensor(self.weight_log_std),
                                                 deterministic=deterministic)
        factor = th.ones(group_action.shape[:-1] + self.group_of.shape, dtype=group_action.dtype,
                         device=group_action.device)
        factor[..., self.weighted] = 1.0 + th.clamp(0.1 * w, -self.weight_amp, self.weight_amp)
        return th.clamp(group_action[..., self.group_of] * factor, -1.0, 1.0)

    def forward(self, obs, deterministic: bool = False):
        mean, log_std, latent = self._group_params(obs)
        action = self.action_dist.actions_from_params(mean, log_std, deterministic=deterministic)
        return self._muscle_controls(action, latent, deterministic)

    def action_log_prob(self, obs):
        mean, log_std, latent = self._group_params(obs)
        action, log_prob = self.action_dist.log_prob_from_params(mean, log_std)
        return self._muscle_controls(action, latent, False), log_prob


class DynSynPolicy(SACPolicy):
    def __init__(self, *args, groups: list[list[int]], weight_log_std: float = 0.5, **kwargs):
        self.groups, self.weight_log_std = groups, weight_log_std
        super().__init__(*args, **kwargs)

    def _get_constructor_parameters(self):
        return {**super()._get_constructor_parameters(), "groups": self.groups, "weight_log_std": self.weight_log_std}

    def make_actor(self, features_extractor=None) -> DynSynActor:
        kwargs = self._update_features_extractor(self.actor_kwargs, features_extractor)
        return DynSynActor(**kwargs, groups=self.groups, weight_log_std=self.weight_log_std).to(self.device)


class DynSynSAC(SAC):
    """SAC whose actor is DynSynActor, with the weight amplitude's schedule over the budget."""

    def __init__(self, *args, weight_amp: float = 0.1, weight_start: float = 0.6, **kwargs):
        self.weight_amp_max, self.weight_start = weight_amp, weight_start
        super().__init__(*args, **kwargs)

    def weight_amp_now(self) -> float:
        done = self.num_timesteps / max(1, self._total_timesteps)
        return self.weight_amp_max * float(np.clip((done - self.weight_start) / (1.0 - self.weight_start), 0.0, 1.0))

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        self.actor.weight_amp.fill_(self.weight_amp_now())
        super().train(gradient_steps=gradient_steps, batch_size=batch_size)
