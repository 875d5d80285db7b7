"""From a study's records to its evidence: statistics over trials (statistics), the paper's
claims and their tests (claims, study_claims), the push-recovery curve (push_curve), the sway
measures of posturography (posturography), the figures (figures) and the renders (render).

May import hbc.core, hbc.records and hbc.model.
"""
