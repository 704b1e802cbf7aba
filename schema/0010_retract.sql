-- 0010_retract.sql - a manufacturer may take back its own submitted
-- version before it is reviewed (docs/review.md, "Retracting"): the new
-- status 'retracted', reached only from 'submitted' and final, recorded
-- like every status change as a review event (submitted -> retracted).
--
-- SQLite cannot alter a CHECK constraint in place.  Widening one (every
-- stored row still satisfies it) is the schema change SQLite documents
-- for writable_schema (lang_altertable.html, "other kinds of table
-- schema changes"): the table's text is edited and the schema reloaded
-- in this same transaction; no row is touched.  Re-creating the two
-- triggers below bumps the schema cookie, so that other connections
-- reload it as well.

PRAGMA writable_schema = ON;
UPDATE sqlite_schema SET sql = replace(sql,
    '(''submitted'', ''published'', ''rejected'', ''withdrawn'')',
    '(''submitted'', ''published'', ''rejected'', ''withdrawn'', ''retracted'')')
WHERE type = 'table' AND name = 'product_version';
PRAGMA writable_schema = RESET;

DROP TRIGGER review_event_legal;
CREATE TRIGGER review_event_legal BEFORE INSERT ON review_event
WHEN NOT ((NEW.from_status = 'submitted'
	AND NEW.to_status IN ('published', 'rejected', 'retracted'))
    OR (NEW.from_status = 'published' AND NEW.to_status = 'withdrawn'))
    OR NEW.from_status IS NOT (SELECT status FROM product_version
	WHERE id = NEW.version_id)
BEGIN SELECT RAISE(ABORT, 'illegal status transition'); END;

DROP TRIGGER product_version_transition;
CREATE TRIGGER product_version_transition BEFORE UPDATE OF status
ON product_version
WHEN NEW.status IS NOT OLD.status AND NOT ((OLD.status = 'submitted'
	AND NEW.status IN ('published', 'rejected', 'retracted'))
    OR (OLD.status = 'published' AND NEW.status = 'withdrawn'))
BEGIN SELECT RAISE(ABORT, 'illegal status transition'); END;
