"""A study as the workflow runs it: its config's design and check (design), its plan of shards
(plan), every controller by name (registry), the runner of seeds that writes a shard (runner),
the baselines' evaluation (baselines), the jobs' resources (job_resources), the code versions
that decide reruns (code_version) and the workflow scripts' helper (workflow_script).

May import every subpackage below it: hbc.core, hbc.records, hbc.model, hbc.control,
hbc.trial, hbc.baselines and hbc.analysis.
"""
