-- The contact event of every fall: body part and position, with the trial's starting
-- heel and toe positions.
WITH start AS (SELECT trial_id, support_points AS start_points FROM frames WHERE frame = 0)
SELECT e.condition, e.trial_id, e.contact_body, e.contact_body_part, e.contact_x, e.contact_y,
       e.fall_duration, start.start_points
FROM events e
JOIN start USING (trial_id)
WHERE e.outcome = 'fell' AND e.contact_body_part IS NOT NULL
ORDER BY e.condition, e.seed;
