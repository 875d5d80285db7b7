-- The study's views over its trial shards ({trials}: a file list or a glob); hbc/records/database.py
-- adds `frames` and `muscle_means` over theirs the same way.
CREATE OR REPLACE VIEW trials AS
SELECT * FROM read_parquet({trials}, hive_partitioning = true, union_by_name = true);

-- One row per trial: what the trial was (quiet standing or pushed), the fall onset (CoM
-- leaves the live support polygon), the contact event (peak body-ground force of a non-foot
-- body, on every physics step), where it happened, and the fall's impact measures.
CREATE OR REPLACE VIEW events AS
SELECT trial_id, model, condition, perturbation, seed, outcome, standing_time,
       fall_onset_time, first_touch_time, contact_time, fall_duration, onset_to_touch,
       contact_body, contact_body_part, contact_site, contact_site_fraction, contact_x, contact_y, contact_z,
       contact_force, contact_force_bw, impact_velocity_z, impact_speed, contact_com_vz,
       head_touched, head_touch_time, pelvis_touched, pelvis_touch_time, hand_touched, hand_touch_time,
       fall_direction_deg, fall_direction, foot_slide, stance_spread_change
FROM trials;
