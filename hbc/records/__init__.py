"""What a study writes and how it is read back: the trial and frame tables' schema, their
atomic writes and checksum verification (tables), the study plan's check of a results folder
(manifest), the SQL views and the sandboxed query (database, sql/), the per-trial muscle
means (muscle_means) and the packages, machine and lock a trial ran with (environment).

May import hbc.core.
"""
