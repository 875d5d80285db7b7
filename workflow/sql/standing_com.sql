-- CoM of every frame of the standing trials after the first $settle seconds, in mm in each
-- trial's body frame: anterior along ($ax, $ay), left along ($lx, $ly), from the trial's
-- initial support centroid. start_origins (k, trial_id, ox, oy) holds those centroids, one
-- row per standing trial of the conditions asked for (start_points.sql; analysis.standing_com).
SELECT o.k,
       ((f.com_x - o.ox) * $ax + (f.com_y - o.oy) * $ay) * 1000 AS ap_mm,
       ((f.com_x - o.ox) * $lx + (f.com_y - o.oy) * $ly) * 1000 AS ml_mm
FROM frames f
JOIN start_origins o USING (trial_id)
WHERE f.time >= $settle
ORDER BY o.k, f.frame;
