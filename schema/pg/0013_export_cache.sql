-- 0013_export_cache.sql - (PostgreSQL dialect of
-- schema/0013_export_cache.sql) the exports made so far, kept so that the
-- same export is not made twice (docs/performance.md, issue 17).  An
-- entry is found by cache_key alone: the SHA-256 of everything its
-- bytes depend on (app/export.c, export_key: the version's identity,
-- head and content hash, its status, its latest QA run, the registry's
-- current signing key, the format and its version, the variant, the
-- transreg version and build, the image plugin), so that an entry whose
-- inputs changed is never found again.  One row per file of the export,
-- seq 0..n_files-1, each with the SHA-256 of its body, checked on every
-- read.  Not a record (export_file is): rows may be deleted, and a
-- newer entry of the same version, format and variant replaces the
-- older one.

CREATE TABLE export_cache (
	cache_key	TEXT NOT NULL CHECK (length(cache_key) = 64),
	seq		INTEGER NOT NULL CHECK (seq >= 0),
	n_files		INTEGER NOT NULL CHECK (n_files > seq),
	version_id	BIGINT NOT NULL REFERENCES product_version(id),
	format		TEXT NOT NULL,
	format_version	INTEGER NOT NULL,
	variant		INTEGER NOT NULL,	-- the TR_EXPORT_* flags
	tool_version	TEXT NOT NULL,
	file_name	TEXT NOT NULL,
	media_type	TEXT NOT NULL,
	sha256		TEXT NOT NULL CHECK (length(sha256) = 64),
	size		BIGINT NOT NULL CHECK (size >= 0),
	body		BYTEA NOT NULL,
	created_at	TEXT NOT NULL,
	PRIMARY KEY (cache_key, seq)
);

CREATE INDEX export_cache_version ON export_cache(version_id, format,
    variant);
