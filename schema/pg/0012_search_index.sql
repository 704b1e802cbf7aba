-- 0012_search_index.sql - the catalog's search table (PostgreSQL dialect
-- of schema/0012_search_index.sql, whose comment says what it holds):
-- one row per product and scope, rebuilt by triggers in the same
-- transaction as every change it shows.  The triggers call
-- tr_search_refresh, one product's rows again from search_source.

CREATE TABLE search_entry (
	scope		INTEGER NOT NULL CHECK (scope IN (0, 1)),
	product_id	BIGINT NOT NULL REFERENCES product(id),
	slug		TEXT NOT NULL,
	search_text	TEXT NOT NULL,
	mfr_slug	TEXT NOT NULL,
	mfr_name	TEXT NOT NULL,
	version_id	BIGINT NOT NULL REFERENCES product_version(id),
	version		INTEGER NOT NULL,
	name		TEXT NOT NULL,
	type		TEXT NOT NULL,
	status		TEXT NOT NULL,
	created_at	TEXT NOT NULL,
	qa_verdict	TEXT,
	t0		DOUBLE PRECISION,
	tdd		DOUBLE PRECISION,
	t_vis_front	DOUBLE PRECISION,
	t_vis_back	DOUBLE PRECISION,
	r_vis_front	DOUBLE PRECISION,
	r_vis_back	DOUBLE PRECISION,
	tdd_front	DOUBLE PRECISION,
	tdd_back	DOUBLE PRECISION,
	rdd_front	DOUBLE PRECISION,
	rdd_back	DOUBLE PRECISION,
	tdir_front	DOUBLE PRECISION,
	tdir_back	DOUBLE PRECISION,
	t_sol_front	DOUBLE PRECISION,
	t_sol_back	DOUBLE PRECISION,
	r_sol_front	DOUBLE PRECISION,
	r_sol_back	DOUBLE PRECISION,
	n_versions	BIGINT NOT NULL,
	PRIMARY KEY (scope, slug)
);

CREATE UNIQUE INDEX search_entry_product ON search_entry(product_id, scope);
CREATE INDEX search_entry_mfr ON search_entry(scope, mfr_slug, slug);
CREATE INDEX search_entry_type ON search_entry(scope, type, slug);
CREATE INDEX search_entry_t0 ON search_entry(scope, t0);
CREATE INDEX search_entry_tdd ON search_entry(scope, tdd);
CREATE INDEX search_entry_text ON search_entry(scope, search_text);
CREATE INDEX search_entry_version ON search_entry(version_id);

CREATE VIEW search_source AS
SELECT 0 AS scope, p.id AS product_id, p.slug AS slug,
    p.slug || chr(10) || v.name || chr(10) || m.name AS search_text,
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
SELECT 1, p.id, p.slug, p.slug || chr(10) || v.name || chr(10) || m.name,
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

CREATE FUNCTION tr_search_refresh(pid BIGINT) RETURNS void
LANGUAGE sql AS $$
	DELETE FROM search_entry WHERE product_id = pid;
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = pid;
$$;

CREATE FUNCTION tr_search_version() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
	PERFORM tr_search_refresh(NEW.product_id);
	RETURN NULL;
END
$$;

-- A row naming a version (qa_run, bsdf_summary): its product's rows,
-- when that version is the one a row shows (which version that is
-- depends on statuses alone: an audit's runs of older versions rebuild
-- nothing).
CREATE FUNCTION tr_search_of_version() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
	IF EXISTS (SELECT 1 FROM search_entry
	    WHERE version_id = NEW.version_id) THEN
		PERFORM tr_search_refresh((SELECT product_id
		    FROM product_version WHERE id = NEW.version_id));
	END IF;
	RETURN NULL;
END
$$;

CREATE FUNCTION tr_search_of_run() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
	IF EXISTS (SELECT 1 FROM search_entry e JOIN qa_run r
	    ON r.version_id = e.version_id WHERE r.id = NEW.run_id) THEN
		PERFORM tr_search_refresh((SELECT v.product_id FROM qa_run r
		    JOIN product_version v ON v.id = r.version_id
		    WHERE r.id = NEW.run_id));
	END IF;
	RETURN NULL;
END
$$;

CREATE TRIGGER search_version_insert AFTER INSERT ON product_version
FOR EACH ROW EXECUTE FUNCTION tr_search_version();
CREATE TRIGGER search_version_status AFTER UPDATE OF status
ON product_version
FOR EACH ROW EXECUTE FUNCTION tr_search_version();
CREATE TRIGGER search_qa_run AFTER INSERT ON qa_run
FOR EACH ROW EXECUTE FUNCTION tr_search_of_version();
CREATE TRIGGER search_qa_derived AFTER INSERT ON qa_derived
FOR EACH ROW EXECUTE FUNCTION tr_search_of_run();
CREATE TRIGGER search_bsdf_summary AFTER INSERT ON bsdf_summary
FOR EACH ROW EXECUTE FUNCTION tr_search_of_version();
