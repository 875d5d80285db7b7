"""The learned baselines: SAC on the muscles and DynSyn, SAC on muscle groups. Their settings
(sac_settings), the environment and its reward (environment), the training (training), its
checkpoints (checkpoints), a trained policy as a controller (sac) and DynSyn's muscle groups
and agent (dynsyn, dynsyn_policy).

May import hbc.core, hbc.records, hbc.model, hbc.control and hbc.trial.
"""
