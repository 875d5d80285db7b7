-- Push test, paired: the same seed (start state and push directions) without and with the exoskeleton.
SELECT off.seed,
       off.outcome AS outcome_without, off.standing_time AS standing_without,
       exo.outcome AS outcome_with, exo.standing_time AS standing_with
FROM trials AS off
JOIN trials AS exo USING (seed)
WHERE off.condition = $without AND exo.condition = $with_exo
ORDER BY off.trial_id;
