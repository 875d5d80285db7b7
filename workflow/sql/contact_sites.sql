-- The contact event of every fall: what the trial was (quiet standing or pushed), the body
-- part and position, the impact measures, with the trial's starting heel and toe positions.
WITH start AS (SELECT trial_id, support_points AS start_points FROM frames WHERE frame = 0)
SELECT e.condition, e.perturbation, e.trial_id, e.contact_body, e.contact_body_part, e.contact_site,
       e.contact_site_fraction, e.contact_x, e.contact_y,
       e.fall_duration, e.contact_force, e.contact_force_bw, e.impact_velocity_z, e.fall_direction,
       start.start_points
FROM events e
JOIN start USING (trial_id)
WHERE e.outcome = 'fell' AND e.contact_body_part IS NOT NULL
ORDER BY e.perturbation DESC, e.condition, e.seed;
