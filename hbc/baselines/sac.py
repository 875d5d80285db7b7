"""A trained SAC or DynSyn policy as a trial's controller."""

from __future__ import annotations

import numpy as np
from stable_baselines3 import SAC

from hbc.baselines.dynsyn_policy import DynSynSAC
from hbc.baselines.environment import controls_of, observation
from hbc.baselines.sac_settings import SacSettings
from hbc.control.interface import Controller
from hbc.model.mujoco_tools import muscle_actuators
from hbc.trial.setup import TrialSetup


class SacController(Controller):
    """A trained policy (SAC's, or DynSyn's with dynsyn true) as a trial's controller: it
    decides every action_period seconds and holds its muscle controls in between. The action
    map and period are the policy's own, as it was trained; settings give them only for a
    policy file that does not record them."""

    def __init__(self, setup: TrialSetup, path, settings: SacSettings | None = None, dynsyn: bool = False):
        agent_class = DynSynSAC if dynsyn else SAC
        settings = settings or SacSettings()
        self.agent = agent_class.load(path, device="cpu")
        self.model, self.profile = setup.model, setup.profile
        self.muscles = muscle_actuators(setup.model)
        self.period = float(getattr(self.agent, "hbc_action_period", settings.action_period))
        self.action_map = getattr(self.agent, "hbc_action_map", settings.action_map)
        stats = getattr(self.agent, "hbc_observation_normalizer", None)
        self.normalizer = None if stats is None else stats | {"mean": np.asarray(stats["mean"]),
                                                              "var": np.asarray(stats["var"])}

    def reset(self, data, rng):
        self.next_time = -np.inf
        self.u = None

    def step(self, data):
        if data.time >= self.next_time - 1e-9:
            obs = observation(self.model, data, self.profile)
            if self.normalizer is not None:  # as VecNormalize did in training
                n = self.normalizer
                obs = np.clip((obs - n["mean"]) / np.sqrt(n["var"] + n["epsilon"]),
                              -n["clip"], n["clip"]).astype(np.float32)
            action, _ = self.agent.predict(obs, deterministic=True)
            self.u = controls_of(action, self.action_map)
            self.next_time = data.time + self.period
        data.ctrl[self.muscles] = self.u
