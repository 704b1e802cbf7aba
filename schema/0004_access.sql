-- 0004_access.sql - access tokens, the review workflow and the status
-- transitions it allows (docs/review.md).
--
-- A token is stored as its BLAKE2b-256 hash only (hex), with a unique
-- label that the audit log names, a role and, for the manufacturer role,
-- the manufacturer's slug (a token may be issued before that
-- manufacturer's first submission creates its row).  Revoking is the
-- only change: revoked_at from NULL to a time.
--
-- review_event is the append-only history of status changes.  A
-- version's status changes only along the transition table (submitted
-- -> published | rejected, published -> withdrawn).  transreg records
-- each change as a review event, inserted first in the same
-- transaction; an event must be a legal transition from the version's
-- current status, and a publishing event for a version whose latest QA
-- run failed, or that has none, needs an override reason.  Triggers
-- enforce all of it, whichever client tries.

CREATE TABLE access_token (
	id		INTEGER PRIMARY KEY,
	label		TEXT NOT NULL UNIQUE,
	role		TEXT NOT NULL CHECK (role IN
			    ('admin', 'reviewer', 'manufacturer')),
	manufacturer	TEXT,			-- slug; manufacturer role only
	token_hash	TEXT NOT NULL UNIQUE,
	created_at	TEXT NOT NULL,
	created_by	TEXT NOT NULL,
	revoked_at	TEXT,
	CHECK ((role = 'manufacturer') = (manufacturer IS NOT NULL))
);

CREATE TABLE review_event (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	from_status	TEXT NOT NULL,
	to_status	TEXT NOT NULL,
	reason		TEXT NOT NULL CHECK (reason <> ''),
	override_reason	TEXT CHECK (override_reason <> ''),
	qa_run_id	INTEGER REFERENCES qa_run(id),
	qa_verdict	TEXT,			-- of that run, when publishing
	superseded_by	INTEGER,		-- version number; withdrawn
	actor		TEXT NOT NULL,
	at		TEXT NOT NULL,
	UNIQUE (version_id, from_status, to_status)
);

CREATE INDEX review_event_version ON review_event(version_id);

CREATE TRIGGER access_token_revoke_only BEFORE UPDATE ON access_token
WHEN NEW.id IS NOT OLD.id OR NEW.label IS NOT OLD.label
    OR NEW.role IS NOT OLD.role OR NEW.manufacturer IS NOT OLD.manufacturer
    OR NEW.token_hash IS NOT OLD.token_hash
    OR NEW.created_at IS NOT OLD.created_at
    OR NEW.created_by IS NOT OLD.created_by
    OR OLD.revoked_at IS NOT NULL OR NEW.revoked_at IS NULL
BEGIN SELECT RAISE(ABORT, 'tokens can only be revoked'); END;
CREATE TRIGGER access_token_nodelete BEFORE DELETE ON access_token
BEGIN SELECT RAISE(ABORT, 'tokens can only be revoked'); END;

CREATE TRIGGER review_event_legal BEFORE INSERT ON review_event
WHEN NOT ((NEW.from_status = 'submitted'
	AND NEW.to_status IN ('published', 'rejected'))
    OR (NEW.from_status = 'published' AND NEW.to_status = 'withdrawn'))
    OR NEW.from_status IS NOT (SELECT status FROM product_version
	WHERE id = NEW.version_id)
BEGIN SELECT RAISE(ABORT, 'illegal status transition'); END;
CREATE TRIGGER review_event_override BEFORE INSERT ON review_event
WHEN NEW.to_status = 'published' AND NEW.override_reason IS NULL
    AND coalesce((SELECT verdict FROM qa_run WHERE version_id =
	NEW.version_id ORDER BY id DESC LIMIT 1), 'fail') = 'fail'
BEGIN SELECT RAISE(ABORT,
    'publishing needs an override reason: QA failed or did not run'); END;
CREATE TRIGGER review_event_noupdate BEFORE UPDATE ON review_event
BEGIN SELECT RAISE(ABORT, 'review events are append-only'); END;
CREATE TRIGGER review_event_nodelete BEFORE DELETE ON review_event
BEGIN SELECT RAISE(ABORT, 'review events are append-only'); END;

CREATE TRIGGER product_version_transition BEFORE UPDATE OF status
ON product_version
WHEN NEW.status IS NOT OLD.status AND NOT ((OLD.status = 'submitted'
	AND NEW.status IN ('published', 'rejected'))
    OR (OLD.status = 'published' AND NEW.status = 'withdrawn'))
BEGIN SELECT RAISE(ABORT, 'illegal status transition'); END;
