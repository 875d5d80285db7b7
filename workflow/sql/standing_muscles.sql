-- Force and activation of the muscles at 1-based list positions $columns, every frame of
-- the standing trials of $conditions after the first $settle seconds.
SELECT t.condition, f.trial_id, f.time,
       list_select(f.muscle_force, $columns) AS force,
       list_select(f.activation, $columns) AS activation
FROM frames f
JOIN trials t USING (trial_id)
WHERE t.outcome = 'stood' AND f.time >= $settle AND list_contains($conditions, t.condition)
ORDER BY t.condition, f.trial_id, f.frame;
