-- The starting heel and toe positions (the first frame's support points) of the standing
-- trials of $conditions, one row a trial.
SELECT t.condition, f.trial_id, f.support_points AS start_points
FROM frames f
JOIN trials t USING (trial_id)
WHERE f.frame = 0 AND t.outcome IN ('quiet', 'stood') AND list_contains($conditions, t.condition)
ORDER BY t.condition, f.trial_id;
