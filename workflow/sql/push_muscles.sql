-- Activation of the muscles at 1-based list positions $columns in the push-test trials,
-- every frame after the first $settle seconds and before the fall started (if it did).
SELECT t.condition, f.trial_id, f.time,
       list_select(f.activation, $columns) AS activation
FROM frames f
JOIN trials t USING (trial_id)
WHERE t.condition IN ($without, $with_exo)
  AND f.time >= $settle
  AND (t.fall_onset_time IS NULL OR f.time < t.fall_onset_time)
ORDER BY t.condition, f.trial_id, f.frame;
