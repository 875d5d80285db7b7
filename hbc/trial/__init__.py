"""One trial: its setup (setup), its loop (loop), the frames it records (frames), its
body-ground touches (impacts), its fall events and feet measures (events) and its summary row
(summary).

May import hbc.core, hbc.records, hbc.model and hbc.control.
"""
