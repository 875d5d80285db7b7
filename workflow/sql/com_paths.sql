-- CoM paths of a few standing trials and one fall ($reference condition first),
-- with the starting heel and toe positions (frame 0) for the initial support polygon.
WITH picked AS (
    (SELECT trial_id FROM trials WHERE outcome IN ('quiet', 'stood')
     ORDER BY condition <> $reference, condition, seed LIMIT $examples)
    UNION ALL
    (SELECT trial_id FROM trials WHERE outcome = 'fell'
     ORDER BY condition <> $reference, condition, seed LIMIT 1)
)
SELECT f.trial_id, t.condition, t.seed, t.outcome, t.fall_onset_time, f.frame, f.time,
       f.com_x, f.com_y,
       CASE WHEN f.frame = 0 THEN f.support_points END AS start_points
FROM frames f
JOIN picked USING (trial_id)
JOIN trials t USING (trial_id)
ORDER BY t.outcome DESC, f.trial_id, f.frame;
