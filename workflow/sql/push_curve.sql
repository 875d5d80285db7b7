-- Outcomes of the push-recovery curve's trials ($conditions).
SELECT condition, seed, outcome, standing_time
FROM trials
WHERE list_contains($conditions, condition)
ORDER BY condition, seed;
