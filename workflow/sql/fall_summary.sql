-- Per condition: trials, outcomes, fall rate and fall timing.
SELECT condition,
       count(*) AS trials,
       count(*) FILTER (outcome = 'stood') AS stood,
       count(*) FILTER (outcome = 'fell') AS fell,
       count(*) FILTER (outcome = 'diverged') AS diverged,
       avg(CASE WHEN outcome = 'fell' THEN 1.0 ELSE 0.0 END) AS fall_rate,
       avg(fall_duration) AS mean_fall_duration,
       avg(standing_time) AS mean_standing_time
FROM events
GROUP BY condition
ORDER BY condition;
