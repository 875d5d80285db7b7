-- Per-trial means of the muscles named in $muscles over the period $period (standing,
-- before_fall, before_push or after_push; hbc/records/muscle_means.py), in the trials of
-- $conditions, only those that stood when $stood_only.
SELECT m.condition, m.trial_id, m.muscle, m.frames, m.mean_force, m.mean_activation, m.rms_activation
FROM muscle_means m
JOIN trials t USING (trial_id)
WHERE m.period = $period AND m.frames > 0
  AND list_contains($conditions, m.condition) AND list_contains($muscles, m.muscle)
  AND (NOT $stood_only OR t.outcome IN ('quiet', 'stood'))
ORDER BY m.condition, m.trial_id, m.muscle_index;
