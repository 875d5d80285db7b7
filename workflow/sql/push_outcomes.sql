-- Push test: trials and how many stood, with and without the exoskeleton.
SELECT condition, count(*) AS trials, count(*) FILTER (outcome IN ('quiet', 'stood')) AS stood
FROM trials
WHERE condition IN ($without, $with_exo)
GROUP BY condition;
