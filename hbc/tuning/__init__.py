"""Bayesian optimisation (bayesian) and the exoskeleton's gains tuned with it (exo).

May import every subpackage below it, hbc.study included.
"""
