"""Every controller by name (the CLI's --controller, the baselines and the study config's
baselines.controllers read this): the untrained ones (hbc/control/controllers.py) and the
learned baselines (hbc/baselines/), `sac` a trained SAC policy and `dynsyn` a trained DynSyn
policy, SAC on muscle groups.
"""

from __future__ import annotations

from hbc.control.controllers import HBC, Passive, PostureHold
from hbc.control.interface import Controller
from hbc.core.errors import ConfigError


def _learned(name: str):
    def factory(setup, policy=None, sac_settings=None):
        from hbc.baselines.sac import SacController  # torch loads only for a learned controller

        if policy is None:
            raise ConfigError(f"controller {name} needs a trained policy (--policy, or the workflow's train_policy rule)")
        return SacController(setup, policy, sac_settings, dynsyn=name == "dynsyn")

    return factory


# name -> factory(setup, **options)
LEARNED = ("sac", "dynsyn")  # controllers that need a trained policy
CONTROLLERS = {"hbc": HBC, "posture": PostureHold, "passive": Passive, **{n: _learned(n) for n in LEARNED}}


def check_name(name: str, where: str = "controller") -> str:
    if name not in CONTROLLERS:
        raise ConfigError(f"unknown {where} {name!r} (known: {', '.join(CONTROLLERS)})")
    return name


def make(name: str, setup, **options) -> Controller:
    """The named controller for trials of setup (built once, reset for every trial)."""
    factory = CONTROLLERS[check_name(name)]
    return factory(setup, **options)
