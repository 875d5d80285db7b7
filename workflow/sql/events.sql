-- The events table: one row per trial (view `events`, hbc/records/sql/views.sql).
SELECT * FROM events ORDER BY condition, seed;
