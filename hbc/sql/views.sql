-- The study's views over its Parquet shards ({trials} and {frames} are file lists or globs).
CREATE OR REPLACE VIEW trials AS
SELECT * FROM read_parquet({trials}, hive_partitioning = true, union_by_name = true);

CREATE OR REPLACE VIEW frames AS
SELECT * FROM read_parquet({frames}, hive_partitioning = true, union_by_name = true);

-- One row per trial: the fall onset (CoM leaves the live support polygon), the contact
-- event (peak body-ground force of a non-foot body) and where it happened.
CREATE OR REPLACE VIEW events AS
SELECT trial_id, model, condition, seed, outcome, standing_time,
       fall_onset_time, contact_time, fall_duration,
       contact_body, contact_body_part, contact_x, contact_y, contact_z
FROM trials;
