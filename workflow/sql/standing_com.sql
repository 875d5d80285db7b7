-- CoM of every frame of the standing trials of $conditions after the first $settle seconds
-- (their starting heel and toe positions: start_points.sql).
SELECT t.condition, f.trial_id, f.com_x, f.com_y
FROM frames f
JOIN trials t USING (trial_id)
WHERE t.outcome = 'stood' AND f.time >= $settle AND list_contains($conditions, t.condition)
ORDER BY t.condition, f.trial_id, f.frame;
