-- 0012_search_index.sql - the catalog's search table: what the product
-- listing shows of each product, one row per product and scope, kept by
-- the registry itself (db/search.c reads it; docs/performance.md,
-- "Scale").
--
-- The listing shows, for each product, the latest version the reader may
-- see (tr_access_may_see): published and withdrawn versions for
-- everyone, every version for reviewers and administrators, and every
-- version of its own products for a manufacturer.  So two scopes
-- answer every reader: scope 0, the latest published or withdrawn
-- version (anyone; a manufacturer for other makers' products), and
-- scope 1, the latest version whatever its status (reviewers and
-- administrators; a manufacturer for its own).  A row holds that
-- version's name, type, status and date, its latest QA run's verdict,
-- T(0) and T_dd, its BSDF summary and the number of versions visible
-- in the scope; a product with no version in a scope has no row there.
-- search_text is the product's slug, the version's name and the
-- manufacturer's name joined by a newline, for the text search (one
-- LIKE instead of three; db/search.c says when that answers the same).
-- The rows are stored in (scope, slug) order (WITHOUT ROWID), the
-- listing's default order, and a scope's rows are read in one range;
-- search_text comes right after the key, as a scan reads a row's
-- columns up to the one it tests.
--
-- The triggers below rebuild a product's rows in the same transaction
-- whenever something they show changes: a version is stored or changes
-- status (every review action: publish, reject, withdraw, retract), a
-- QA run or its derived values are stored, a BSDF summary is stored.
-- Manufacturers, products and stored versions are otherwise immutable
-- (0001), so nothing else can change a row.  search_source is the
-- listing's definition, the old per-search query; the triggers and the
-- fill below read it for one product or for all.  Existing registries
-- are filled here.

CREATE TABLE search_entry (
	scope		INTEGER NOT NULL CHECK (scope IN (0, 1)),
	product_id	INTEGER NOT NULL REFERENCES product(id),
	slug		TEXT NOT NULL,
	search_text	TEXT NOT NULL,
	mfr_slug	TEXT NOT NULL,
	mfr_name	TEXT NOT NULL,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	version		INTEGER NOT NULL,
	name		TEXT NOT NULL,
	type		TEXT NOT NULL,
	status		TEXT NOT NULL,
	created_at	TEXT NOT NULL,
	qa_verdict	TEXT,
	t0		REAL,
	tdd		REAL,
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
	n_versions	INTEGER NOT NULL,
	PRIMARY KEY (scope, slug)
) WITHOUT ROWID;

CREATE UNIQUE INDEX search_entry_product ON search_entry(product_id, scope);
CREATE INDEX search_entry_mfr ON search_entry(scope, mfr_slug, slug);
CREATE INDEX search_entry_type ON search_entry(scope, type, slug);
CREATE INDEX search_entry_t0 ON search_entry(scope, t0);
CREATE INDEX search_entry_tdd ON search_entry(scope, tdd);
CREATE INDEX search_entry_text ON search_entry(scope, search_text);
CREATE INDEX search_entry_version ON search_entry(version_id);

CREATE VIEW search_source AS
SELECT 0 AS scope, p.id AS product_id, p.slug AS slug,
    p.slug || char(10) || v.name || char(10) || m.name AS search_text,
    m.slug AS mfr_slug, m.name AS mfr_name, v.id AS version_id,
    v.version AS version,
    v.name AS name, v.type AS type, v.status AS status,
    v.created_at AS created_at, q.verdict AS qa_verdict, d.t0 AS t0,
    d.tdd AS tdd, s.t_vis_front, s.t_vis_back, s.r_vis_front, s.r_vis_back,
    s.tdd_front, s.tdd_back, s.rdd_front, s.rdd_back, s.tdir_front,
    s.tdir_back, s.t_sol_front, s.t_sol_back, s.r_sol_front, s.r_sol_back,
    (SELECT count(*) FROM product_version y WHERE y.product_id = p.id
	AND y.status IN ('published', 'withdrawn')) AS n_versions
FROM product p JOIN manufacturer m ON m.id = p.manufacturer_id
JOIN product_version v ON v.product_id = p.id AND v.version =
    (SELECT max(x.version) FROM product_version x WHERE
	x.product_id = p.id AND x.status IN ('published', 'withdrawn'))
LEFT JOIN qa_run q ON q.id =
    (SELECT max(r.id) FROM qa_run r WHERE r.version_id = v.id)
LEFT JOIN qa_derived d ON d.run_id = q.id
LEFT JOIN bsdf_summary s ON s.version_id = v.id
UNION ALL
SELECT 1, p.id, p.slug, p.slug || char(10) || v.name || char(10) || m.name,
    m.slug, m.name, v.id, v.version, v.name, v.type,
    v.status, v.created_at, q.verdict, d.t0, d.tdd, s.t_vis_front,
    s.t_vis_back, s.r_vis_front, s.r_vis_back, s.tdd_front, s.tdd_back,
    s.rdd_front, s.rdd_back, s.tdir_front, s.tdir_back, s.t_sol_front,
    s.t_sol_back, s.r_sol_front, s.r_sol_back,
    (SELECT count(*) FROM product_version y WHERE y.product_id = p.id)
FROM product p JOIN manufacturer m ON m.id = p.manufacturer_id
JOIN product_version v ON v.product_id = p.id AND v.version =
    (SELECT max(x.version) FROM product_version x WHERE
	x.product_id = p.id)
LEFT JOIN qa_run q ON q.id =
    (SELECT max(r.id) FROM qa_run r WHERE r.version_id = v.id)
LEFT JOIN qa_derived d ON d.run_id = q.id
LEFT JOIN bsdf_summary s ON s.version_id = v.id;

INSERT INTO search_entry SELECT * FROM search_source;

-- One product's rows again, after any change they may show.
CREATE TRIGGER search_version_insert AFTER INSERT ON product_version
BEGIN
	DELETE FROM search_entry WHERE product_id = NEW.product_id;
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = NEW.product_id;
END;

CREATE TRIGGER search_version_status AFTER UPDATE OF status
ON product_version
BEGIN
	DELETE FROM search_entry WHERE product_id = NEW.product_id;
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = NEW.product_id;
END;

-- A QA run or a BSDF summary changes a row only when its version is the
-- one a row shows (which version that is depends on statuses alone):
-- an audit's runs of older versions rebuild nothing.
CREATE TRIGGER search_qa_run AFTER INSERT ON qa_run
WHEN EXISTS (SELECT 1 FROM search_entry WHERE version_id = NEW.version_id)
BEGIN
	DELETE FROM search_entry WHERE product_id = (SELECT product_id
	    FROM product_version WHERE id = NEW.version_id);
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = (SELECT product_id FROM product_version
		WHERE id = NEW.version_id);
END;

CREATE TRIGGER search_qa_derived AFTER INSERT ON qa_derived
WHEN EXISTS (SELECT 1 FROM search_entry e JOIN qa_run r
    ON r.version_id = e.version_id WHERE r.id = NEW.run_id)
BEGIN
	DELETE FROM search_entry WHERE product_id = (SELECT v.product_id
	    FROM qa_run r JOIN product_version v ON v.id = r.version_id
	    WHERE r.id = NEW.run_id);
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = (SELECT v.product_id FROM qa_run r
		JOIN product_version v ON v.id = r.version_id
		WHERE r.id = NEW.run_id);
END;

CREATE TRIGGER search_bsdf_summary AFTER INSERT ON bsdf_summary
WHEN EXISTS (SELECT 1 FROM search_entry WHERE version_id = NEW.version_id)
BEGIN
	DELETE FROM search_entry WHERE product_id = (SELECT product_id
	    FROM product_version WHERE id = NEW.version_id);
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = (SELECT product_id FROM product_version
		WHERE id = NEW.version_id);
END;

