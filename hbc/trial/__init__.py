"""One trial: its setup (setup), its loop (loop), the frames it records (frames), the ground
reaction under each foot (ground_reaction), its joint moments (joint_moments), its
body-ground touches (impacts), its fall events and feet measures (events), its
quiet-standing measures (standing) and its summary row (summary).

May import hbc.core, hbc.records, hbc.model and hbc.control.
"""
