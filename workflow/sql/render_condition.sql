-- The trial rendered for a condition ($c): its first by id.
SELECT * FROM trials WHERE condition = $c ORDER BY trial_id LIMIT 1
