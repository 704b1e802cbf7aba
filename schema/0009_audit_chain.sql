-- 0009_audit_chain.sql - a tamper-evident audit log (docs/trust.md, "The
-- audit chain").  Every row written from now on carries prev_hash, the
-- hash of the row before it, and hash, the SHA-256 of its own fields and
-- prev_hash, both computed by transreg (db/db.c, tr_db__audit) in the
-- write transaction; 'transreg verify --log' recomputes them.
--
-- The rows written before this migration cannot be given hashes (the
-- log is append-only, and SQL has no SHA-256 here): they are the chain's
-- unchained prefix.  audit_chain records, once and for all, where that
-- prefix ends (the highest id at migration); the first chained row's
-- prev_hash is the SHA-256 of the whole prefix.

ALTER TABLE audit_log ADD COLUMN prev_hash TEXT
    CHECK (prev_hash IS NULL OR length(prev_hash) = 64);
ALTER TABLE audit_log ADD COLUMN hash TEXT
    CHECK (hash IS NULL OR length(hash) = 64);

CREATE TABLE audit_chain (
	id		INTEGER PRIMARY KEY CHECK (id = 1),
	last_unchained	INTEGER NOT NULL CHECK (last_unchained >= 0),
	started_at	TEXT NOT NULL
);

INSERT INTO audit_chain (id, last_unchained, started_at)
SELECT 1, coalesce(max(id), 0), strftime('%Y-%m-%dT%H:%M:%SZ', 'now')
FROM audit_log;

CREATE TRIGGER audit_chain_noupdate BEFORE UPDATE ON audit_chain
BEGIN SELECT RAISE(ABORT, 'the audit chain''s start is fixed'); END;
CREATE TRIGGER audit_chain_nodelete BEFORE DELETE ON audit_chain
BEGIN SELECT RAISE(ABORT, 'the audit chain''s start is fixed'); END;

-- Signed release statements: one per published version (docs/trust.md,
-- "Release statements").  statement is the exact text that was signed,
-- signature its .minisig.
CREATE TABLE release_statement (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL UNIQUE REFERENCES product_version(id),
	statement	TEXT NOT NULL,
	signature	TEXT NOT NULL,
	key_id		TEXT NOT NULL CHECK (length(key_id) = 16),
	created_at	TEXT NOT NULL
);

CREATE TRIGGER release_statement_noupdate BEFORE UPDATE ON release_statement
BEGIN SELECT RAISE(ABORT, 'release statements are append-only'); END;
CREATE TRIGGER release_statement_nodelete BEFORE DELETE ON release_statement
BEGIN SELECT RAISE(ABORT, 'release statements are append-only'); END;
