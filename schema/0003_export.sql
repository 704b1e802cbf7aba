-- 0003_export.sql - every file an export wrote, with its hash, so that
-- 'transreg export --verify FILE' can recognise a file and say whether it
-- is unmodified and current or superseded.  Append-only.

CREATE TABLE export_file (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	format		TEXT NOT NULL,
	format_version	INTEGER NOT NULL,
	file_name	TEXT NOT NULL,
	sha256		TEXT NOT NULL,
	size		INTEGER NOT NULL CHECK (size >= 0),
	tool_version	TEXT NOT NULL,
	created_at	TEXT NOT NULL,
	UNIQUE (version_id, format, file_name, sha256, tool_version)
);

CREATE INDEX export_file_sha256 ON export_file(sha256);

CREATE TRIGGER export_file_noupdate BEFORE UPDATE ON export_file
BEGIN SELECT RAISE(ABORT, 'export records are append-only'); END;
CREATE TRIGGER export_file_nodelete BEFORE DELETE ON export_file
BEGIN SELECT RAISE(ABORT, 'export records are append-only'); END;
