-- The trial of the rendered fall: a fall that reached its contact event (contact_time), of
-- the reference condition if one did ($ref), the first by id; with none, a trial that fell,
-- else any trial (the picture then says that no fall reached the ground).
SELECT * FROM trials
ORDER BY outcome = 'fell' AND contact_time IS NOT NULL DESC, outcome = 'fell' DESC, condition = $ref DESC, trial_id
LIMIT 1
