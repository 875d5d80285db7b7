-- Centre of pressure under both feet and CoM (m, world axes) of every frame of each trial's
-- standing stretch: from $settle s until its fall onset (its end where it stood). k is the
-- trial's index in the registered posturography_trials (trial_id, fall_onset_time); rows are
-- ordered by k and time (hbc/analysis/posturography.py).
SELECT p.k, f.time, f.cop_x, f.cop_y, f.com_x, f.com_y
FROM frames f
JOIN posturography_trials p USING (trial_id)
WHERE f.time >= $settle AND (p.fall_onset_time IS NULL OR f.time < p.fall_onset_time)
ORDER BY p.k, f.frame;
