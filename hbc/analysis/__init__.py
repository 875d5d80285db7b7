"""From a study's records to its evidence: statistics over trials (statistics), the paper's
claims and their tests (claims, study_claims), the push-recovery curve (push_curve), the sway
measures of posturography (posturography), the figures (figures), the renders (render) and
the export to OpenSim and C3D files (export).

May import hbc.core, hbc.records and hbc.model.
"""
