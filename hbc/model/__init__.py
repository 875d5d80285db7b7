"""The body as MuJoCo loads it and everything known about it before any control: the profile
(profiles/ and its resolution against a model), the model's build with a condition's changes
(build), its natural posture and stance, its support points, muscle curves, the exoskeleton's
actuators (device), a push (push), a trial's seeded start state (start) and the lookups
of MuJoCo objects by name and kind (mujoco_tools).

May import hbc.core.
"""
