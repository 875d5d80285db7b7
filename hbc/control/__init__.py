"""Controllers behind one interface (interface): the low-level controller from target muscle
lengths to excitations (low_level), the MPPI planner (mppi), its rollouts on a rollout model
(rollouts, rollout_model), the balance cost (cost), the exoskeleton's policy (device_policy)
and the untrained controllers built from them (controllers).

May import hbc.core and hbc.model.
"""
