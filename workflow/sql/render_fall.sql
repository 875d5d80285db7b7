-- The trial of the rendered fall: a trial that fell, of the reference condition if one did
-- ($ref), the first by id.
SELECT * FROM trials ORDER BY outcome = 'fell' DESC, condition = $ref DESC, trial_id LIMIT 1
