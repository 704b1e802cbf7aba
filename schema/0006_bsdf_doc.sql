-- 0006_bsdf_doc.sql - a BSDF XML file as it came in (docs/formats.md,
-- "BSDF XML"): every band and direction block, the layer's material and
-- thermal data, the file's comments.  One bsdf_doc per bsdf-xml
-- measurement; its blocks hold the values as packed little-endian
-- doubles, value[o * n_cols + i] (outgoing row o, incident column i,
-- whatever IncidentDataStructure the file used) for a Klems matrix, the
-- leaves in file order for a tensor tree (tree_shape gives the nesting).
-- Immutable like the version's other data.

CREATE TABLE bsdf_doc (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	seq		INTEGER NOT NULL,
	raw_file_id	INTEGER REFERENCES raw_file(id),
	structure	TEXT NOT NULL,
	comments	TEXT,
	UNIQUE (version_id, seq)
);

CREATE TABLE bsdf_field (
	doc_id		INTEGER NOT NULL REFERENCES bsdf_doc(id),
	seq		INTEGER NOT NULL,
	name		TEXT NOT NULL,
	unit		TEXT,
	value		TEXT NOT NULL,
	PRIMARY KEY (doc_id, seq)
);

CREATE TABLE bsdf_block (
	doc_id		INTEGER NOT NULL REFERENCES bsdf_doc(id),
	seq		INTEGER NOT NULL,
	wavelength	TEXT NOT NULL,
	wavelength_unit	TEXT,
	source_spectrum	TEXT,
	detector_spectrum TEXT,
	direction	TEXT NOT NULL,
	column_basis	TEXT,
	row_basis	TEXT,
	data_type	TEXT,
	tree		INTEGER NOT NULL CHECK (tree IN (0, 3, 4)),
	n_rows		INTEGER NOT NULL CHECK (n_rows >= 0),
	n_cols		INTEGER NOT NULL CHECK (n_cols >= 0),
	n_values	INTEGER NOT NULL CHECK (n_values >= 0),
	value		BLOB NOT NULL,
	tree_shape	TEXT,
	PRIMARY KEY (doc_id, seq)
);

-- The summary practitioners compare (the IGSDB columns; qa/summary.h),
-- one row per version with a BSDF XML document, for search and sort.
-- NULL where the file has no block for a column.
CREATE TABLE bsdf_summary (
	version_id	INTEGER PRIMARY KEY REFERENCES product_version(id),
	t_vis_front	REAL,
	t_vis_back	REAL,
	r_vis_front	REAL,
	r_vis_back	REAL,
	tdd_front	REAL,
	tdd_back	REAL,
	rdd_front	REAL,
	rdd_back	REAL,
	tdir_front	REAL,
	tdir_back	REAL,
	t_sol_front	REAL,
	t_sol_back	REAL,
	r_sol_front	REAL,
	r_sol_back	REAL,
	doc_id		INTEGER NOT NULL REFERENCES bsdf_doc(id)
);
CREATE INDEX bsdf_summary_t_vis_front ON bsdf_summary(t_vis_front);
CREATE INDEX bsdf_summary_tdd_front ON bsdf_summary(tdd_front);

CREATE INDEX bsdf_doc_version ON bsdf_doc(version_id);

CREATE TRIGGER bsdf_doc_noupdate BEFORE UPDATE ON bsdf_doc
BEGIN SELECT RAISE(ABORT, 'BSDF documents are immutable'); END;
CREATE TRIGGER bsdf_doc_nodelete BEFORE DELETE ON bsdf_doc
BEGIN SELECT RAISE(ABORT, 'BSDF documents are immutable'); END;
CREATE TRIGGER bsdf_field_noupdate BEFORE UPDATE ON bsdf_field
BEGIN SELECT RAISE(ABORT, 'BSDF documents are immutable'); END;
CREATE TRIGGER bsdf_field_nodelete BEFORE DELETE ON bsdf_field
BEGIN SELECT RAISE(ABORT, 'BSDF documents are immutable'); END;
CREATE TRIGGER bsdf_block_noupdate BEFORE UPDATE ON bsdf_block
BEGIN SELECT RAISE(ABORT, 'BSDF documents are immutable'); END;
CREATE TRIGGER bsdf_block_nodelete BEFORE DELETE ON bsdf_block
BEGIN SELECT RAISE(ABORT, 'BSDF documents are immutable'); END;
CREATE TRIGGER bsdf_summary_noupdate BEFORE UPDATE ON bsdf_summary
BEGIN SELECT RAISE(ABORT, 'BSDF documents are immutable'); END;
CREATE TRIGGER bsdf_summary_nodelete BEFORE DELETE ON bsdf_summary
BEGIN SELECT RAISE(ABORT, 'BSDF documents are immutable'); END;
