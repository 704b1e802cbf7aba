-- 0001_init.sql - the registry's first schema (SQLite dialect).
--
-- A product has numbered versions; a version holds measurement sets
-- (gonio BTDF/BRDF, one row per incident direction with its samples as
-- BLOBs of packed little-endian doubles), sphere curves, provenance and
-- the raw files byte for byte.  Stored versions are immutable: triggers
-- refuse UPDATE and DELETE of their data, whichever client tries.  Only
-- a version's status may change.  The audit log is append-only.

CREATE TABLE manufacturer (
	id		INTEGER PRIMARY KEY,
	slug		TEXT NOT NULL UNIQUE,
	name		TEXT NOT NULL,
	contact		TEXT,
	created_at	TEXT NOT NULL
);

CREATE TABLE product (
	id		INTEGER PRIMARY KEY,
	slug		TEXT NOT NULL UNIQUE,
	manufacturer_id	INTEGER NOT NULL REFERENCES manufacturer(id),
	created_at	TEXT NOT NULL
);

CREATE TABLE product_version (
	id		INTEGER PRIMARY KEY,
	product_id	INTEGER NOT NULL REFERENCES product(id),
	version		INTEGER NOT NULL CHECK (version >= 1),
	status		TEXT NOT NULL DEFAULT 'submitted' CHECK (status IN
			    ('submitted', 'published', 'rejected', 'withdrawn')),
	name		TEXT NOT NULL,
	type		TEXT NOT NULL,
	thickness_mm	REAL,
	description	TEXT,
	note		TEXT,
	diffuse_reflectance	REAL,
	specular_reflectance	REAL,
	submitter	TEXT NOT NULL,
	created_at	TEXT NOT NULL,
	content_sha256	TEXT NOT NULL,
	manifest_json	TEXT NOT NULL,
	UNIQUE (product_id, version)
);

CREATE TABLE provenance (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	lab		TEXT,
	instrument	TEXT,
	method		TEXT,
	operator	TEXT,
	measured_on	TEXT,
	sample_id	TEXT,
	sample_size	TEXT,
	illuminated_diameter_mm	REAL,
	detector_solid_angle_sr	REAL,
	relative_uncertainty	REAL,
	detection_limit		REAL,
	orientation	TEXT,
	notes		TEXT
);

CREATE TABLE raw_file (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	seq		INTEGER NOT NULL,
	path		TEXT NOT NULL,
	size		INTEGER NOT NULL CHECK (size >= 0),
	sha256		TEXT NOT NULL,
	content		BLOB NOT NULL,
	UNIQUE (version_id, seq),
	UNIQUE (version_id, path)
);

CREATE TABLE measurement_set (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	seq		INTEGER NOT NULL,
	kind		TEXT NOT NULL CHECK (kind IN ('btdf', 'brdf')),
	side		TEXT NOT NULL CHECK (side IN ('front', 'back')),
	layout		TEXT NOT NULL CHECK (layout IN ('points', 'sectors')),
	format		TEXT NOT NULL,
	provenance_id	INTEGER NOT NULL REFERENCES provenance(id),
	UNIQUE (version_id, seq)
);

-- theta_deg, phi_deg, value: n_samples packed doubles each; bounds:
-- 4 * n_samples doubles (theta_lo..., theta_hi..., phi_lo..., phi_hi...)
-- for sector grids, NULL for scattered points.
CREATE TABLE incidence (
	id		INTEGER PRIMARY KEY,
	set_id		INTEGER NOT NULL REFERENCES measurement_set(id),
	seq		INTEGER NOT NULL,
	theta_in_deg	REAL NOT NULL,
	phi_in_deg	REAL NOT NULL,
	n_samples	INTEGER NOT NULL CHECK (n_samples >= 0),
	theta_deg	BLOB NOT NULL,
	phi_deg		BLOB NOT NULL,
	value		BLOB NOT NULL,
	bounds		BLOB,
	raw_file_id	INTEGER REFERENCES raw_file(id),
	UNIQUE (set_id, seq)
);

CREATE TABLE sphere_curve (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	seq		INTEGER NOT NULL,
	quantity	TEXT NOT NULL CHECK (quantity IN
			    ('transmittance', 'reflectance')),
	side		TEXT NOT NULL CHECK (side IN ('front', 'back')),
	format		TEXT NOT NULL,
	provenance_id	INTEGER NOT NULL REFERENCES provenance(id),
	n_points	INTEGER NOT NULL CHECK (n_points >= 1),
	theta_deg	BLOB NOT NULL,
	value		BLOB NOT NULL,
	uncertainty	BLOB NOT NULL,
	raw_file_id	INTEGER REFERENCES raw_file(id),
	UNIQUE (version_id, seq)
);

CREATE TABLE audit_log (
	id		INTEGER PRIMARY KEY,
	at		TEXT NOT NULL,
	actor		TEXT NOT NULL,
	action		TEXT NOT NULL,
	target		TEXT NOT NULL,
	detail		TEXT
);

CREATE INDEX product_version_product ON product_version(product_id);
CREATE INDEX raw_file_version ON raw_file(version_id);
CREATE INDEX measurement_set_version ON measurement_set(version_id);
CREATE INDEX incidence_set ON incidence(set_id);
CREATE INDEX sphere_curve_version ON sphere_curve(version_id);
CREATE INDEX provenance_version ON provenance(version_id);

-- Immutability.  A stored version's data never change; corrections are a
-- new version.
CREATE TRIGGER product_version_immutable BEFORE UPDATE ON product_version
WHEN NEW.id IS NOT OLD.id OR NEW.product_id IS NOT OLD.product_id
    OR NEW.version IS NOT OLD.version OR NEW.name IS NOT OLD.name
    OR NEW.type IS NOT OLD.type OR NEW.thickness_mm IS NOT OLD.thickness_mm
    OR NEW.description IS NOT OLD.description OR NEW.note IS NOT OLD.note
    OR NEW.diffuse_reflectance IS NOT OLD.diffuse_reflectance
    OR NEW.specular_reflectance IS NOT OLD.specular_reflectance
    OR NEW.submitter IS NOT OLD.submitter
    OR NEW.created_at IS NOT OLD.created_at
    OR NEW.content_sha256 IS NOT OLD.content_sha256
    OR NEW.manifest_json IS NOT OLD.manifest_json
BEGIN SELECT RAISE(ABORT, 'product versions are immutable'); END;
CREATE TRIGGER product_version_nodelete BEFORE DELETE ON product_version
BEGIN SELECT RAISE(ABORT, 'product versions are immutable'); END;
CREATE TRIGGER provenance_noupdate BEFORE UPDATE ON provenance
BEGIN SELECT RAISE(ABORT, 'provenance is immutable'); END;
CREATE TRIGGER provenance_nodelete BEFORE DELETE ON provenance
BEGIN SELECT RAISE(ABORT, 'provenance is immutable'); END;
CREATE TRIGGER raw_file_noupdate BEFORE UPDATE ON raw_file
BEGIN SELECT RAISE(ABORT, 'raw files are immutable'); END;
CREATE TRIGGER raw_file_nodelete BEFORE DELETE ON raw_file
BEGIN SELECT RAISE(ABORT, 'raw files are immutable'); END;
CREATE TRIGGER measurement_set_noupdate BEFORE UPDATE ON measurement_set
BEGIN SELECT RAISE(ABORT, 'measurement sets are immutable'); END;
CREATE TRIGGER measurement_set_nodelete BEFORE DELETE ON measurement_set
BEGIN SELECT RAISE(ABORT, 'measurement sets are immutable'); END;
CREATE TRIGGER incidence_noupdate BEFORE UPDATE ON incidence
BEGIN SELECT RAISE(ABORT, 'measurements are immutable'); END;
CREATE TRIGGER incidence_nodelete BEFORE DELETE ON incidence
BEGIN SELECT RAISE(ABORT, 'measurements are immutable'); END;
CREATE TRIGGER sphere_curve_noupdate BEFORE UPDATE ON sphere_curve
BEGIN SELECT RAISE(ABORT, 'sphere curves are immutable'); END;
CREATE TRIGGER sphere_curve_nodelete BEFORE DELETE ON sphere_curve
BEGIN SELECT RAISE(ABORT, 'sphere curves are immutable'); END;
CREATE TRIGGER audit_log_noupdate BEFORE UPDATE ON audit_log
BEGIN SELECT RAISE(ABORT, 'the audit log is append-only'); END;
CREATE TRIGGER audit_log_nodelete BEFORE DELETE ON audit_log
BEGIN SELECT RAISE(ABORT, 'the audit log is append-only'); END;
