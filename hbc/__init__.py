"""Hierarchical Balance Control: whole-body standing balance on musculoskeletal models."""

__version__ = "0.1.0"
