-- CoM of every frame of the standing trials of $conditions after the first $settle seconds,
-- with each trial's starting heel and toe positions.
WITH start AS (SELECT trial_id, support_points AS start_points FROM frames WHERE frame = 0)
SELECT t.condition, f.trial_id, f.com_x, f.com_y, start.start_points
FROM frames f
JOIN trials t USING (trial_id)
JOIN start USING (trial_id)
WHERE t.outcome = 'stood' AND f.time >= $settle AND list_contains($conditions, t.condition)
ORDER BY t.condition, f.trial_id, f.frame;
