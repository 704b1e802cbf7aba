-- 0010_retract.sql - a manufacturer may take back its own submitted
-- version before it is reviewed (PostgreSQL dialect of
-- schema/0010_retract.sql; docs/review.md, "Retracting"): the new status
-- 'retracted', reached only from 'submitted' and final, recorded like
-- every status change as a review event (submitted -> retracted).  The
-- triggers of 0004 call tr_transition_legal, so replacing it changes
-- both the review_event check and the product_version transition.

ALTER TABLE product_version DROP CONSTRAINT product_version_status_check;
ALTER TABLE product_version ADD CONSTRAINT product_version_status_check
    CHECK (status IN
    ('submitted', 'published', 'rejected', 'withdrawn', 'retracted'));

CREATE OR REPLACE FUNCTION tr_transition_legal(from_status TEXT,
    to_status TEXT)
RETURNS BOOLEAN LANGUAGE sql IMMUTABLE AS $$
	SELECT (from_status = 'submitted'
	    AND to_status IN ('published', 'rejected', 'retracted'))
	    OR (from_status = 'published' AND to_status = 'withdrawn')
$$;
