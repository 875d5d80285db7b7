-- Per condition: what its trials were (quiet standing or pushed), outcomes, fall rate, fall
-- timing and the mean impact of its falls.
SELECT condition,
       any_value(perturbation) AS perturbation,
       count(*) AS trials,
       count(*) FILTER (outcome IN ('quiet', 'stood')) AS stood,
       count(*) FILTER (outcome = 'quiet') AS quiet,
       count(*) FILTER (outcome = 'fell') AS fell,
       count(*) FILTER (outcome = 'diverged') AS diverged,
       avg(CASE WHEN outcome = 'fell' THEN 1.0 ELSE 0.0 END) AS fall_rate,
       avg(fall_duration) AS mean_fall_duration,
       avg(standing_time) AS mean_standing_time,
       avg(contact_force_bw) AS mean_contact_force_bw,
       avg(impact_velocity_z) AS mean_impact_velocity_z,
       count(*) FILTER (head_touched) AS head_touched,
       count(*) FILTER (pelvis_touched) AS pelvis_touched,
       count(*) FILTER (hand_touched) AS hand_touched,
       avg(foot_slide) AS mean_foot_slide
FROM events
GROUP BY condition
ORDER BY condition;
