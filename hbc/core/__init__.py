"""The settings and the checks everything else rests on: the errors the CLI turns into one
line and exit 2 (errors), the range of every number (limits) and the controller's, planner's
and cost's settings with their merge and validation (config).

Imports nothing of hbc outside itself.
"""
