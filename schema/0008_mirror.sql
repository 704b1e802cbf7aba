-- 0008_mirror.sql - what 'transreg mirror pull' copied from other
-- registries (docs/trust.md): the public keys trusted for each origin,
-- and each mirrored export with its signature, byte for byte as the
-- origin served them, so that this registry's server serves the same
-- bytes and the same signatures.  Stored only after every signature and
-- hash has verified; append-only.

CREATE TABLE mirror_key (
	id		INTEGER PRIMARY KEY,
	origin		TEXT NOT NULL,		-- the origin's base URL
	key_id		TEXT NOT NULL CHECK (length(key_id) = 16),
	public_key	TEXT NOT NULL CHECK (length(public_key) = 56),
	trusted_at	TEXT NOT NULL,
	UNIQUE (origin, key_id)
);

CREATE TABLE mirror_export (
	id		INTEGER PRIMARY KEY,
	origin		TEXT NOT NULL,
	product		TEXT NOT NULL,
	version		INTEGER NOT NULL CHECK (version >= 1),
	format		TEXT NOT NULL,
	file_name	TEXT NOT NULL,
	media_type	TEXT NOT NULL,
	body		BLOB NOT NULL,
	sha256		TEXT NOT NULL,
	signature	TEXT NOT NULL,		-- the .minisig, as served
	key_id		TEXT NOT NULL,
	fetched_at	TEXT NOT NULL,
	UNIQUE (product, version, format)
);

CREATE INDEX mirror_export_sha256 ON mirror_export(sha256);

CREATE TRIGGER mirror_key_noupdate BEFORE UPDATE ON mirror_key
BEGIN SELECT RAISE(ABORT, 'mirrored keys are append-only'); END;
CREATE TRIGGER mirror_key_nodelete BEFORE DELETE ON mirror_key
BEGIN SELECT RAISE(ABORT, 'mirrored keys are append-only'); END;
CREATE TRIGGER mirror_export_noupdate BEFORE UPDATE ON mirror_export
BEGIN SELECT RAISE(ABORT, 'mirrored exports are append-only'); END;
CREATE TRIGGER mirror_export_nodelete BEFORE DELETE ON mirror_export
BEGIN SELECT RAISE(ABORT, 'mirrored exports are append-only'); END;
