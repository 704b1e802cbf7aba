-- 0014_search_trigram.sql - a trigram index over the search table's text
-- (search_entry.search_text, schema 0012), for the catalog's text search,
-- an index per sort key of the listing, and a cheaper rebuild of a
-- product's rows (db/search.c; docs/performance.md, "Scale").
--
-- A text search is a LIKE of '%text%' over search_text, which no B-tree
-- index can answer: every row of the scope was read.  search_trgm is an
-- FTS5 table with the trigram tokenizer (SQLite 3.34 and later), one row
-- per search_entry row, rowid product_id * 2 + scope.  For a text of
-- three characters or more, db/search.c takes the rows holding its
-- rarest trigrams as candidates (each row holding the text holds every
-- trigram of it, as the tokenizer folds case for every letter, a
-- superset of LIKE's ASCII folding) and applies the exact LIKE of
-- before to them, so that the answers, and the counts, stay the same.
-- Shorter texts have no trigram and are matched by the scan.
--
-- search_entry's rows are written by the triggers of 0012 (replaced at
-- the end of this file); the triggers below follow every row written,
-- whatever writes it, so the index is kept in the same transaction.
-- Existing registries are filled here.

CREATE VIRTUAL TABLE search_trgm USING fts5(search_text,
    tokenize = 'trigram');

INSERT INTO search_trgm (rowid, search_text)
    SELECT product_id * 2 + scope, search_text FROM search_entry;

CREATE TRIGGER search_trgm_insert AFTER INSERT ON search_entry
BEGIN
	INSERT INTO search_trgm (rowid, search_text)
	    VALUES (NEW.product_id * 2 + NEW.scope, NEW.search_text);
END;

CREATE TRIGGER search_trgm_delete AFTER DELETE ON search_entry
BEGIN
	DELETE FROM search_trgm WHERE rowid = OLD.product_id * 2 + OLD.scope;
END;

CREATE TRIGGER search_trgm_update AFTER UPDATE OF search_text ON search_entry
WHEN OLD.search_text IS NOT NEW.search_text
BEGIN
	DELETE FROM search_trgm WHERE rowid = OLD.product_id * 2 + OLD.scope;
	INSERT INTO search_trgm (rowid, search_text)
	    VALUES (NEW.product_id * 2 + NEW.scope, NEW.search_text);
END;

-- One index per sort key of the listing and direction (db/search.c,
-- sorts[]), in the order the listing sorts (unknown values last in
-- either direction, then the slug), so that a sorted page reads its
-- offset and limit from the index instead of sorting the whole scope.
-- The ascending manufacturer and type orders are 0012's
-- search_entry_mfr and search_entry_type; the slug order is the key.
CREATE INDEX search_entry_by_name ON search_entry(scope, lower(name), slug);
CREATE INDEX search_entry_by_name_desc ON search_entry(scope,
    lower(name) DESC, slug);
CREATE INDEX search_entry_by_manufacturer_desc ON search_entry(scope,
    mfr_slug DESC, slug);
CREATE INDEX search_entry_by_type_desc ON search_entry(scope, type DESC,
    slug);
CREATE INDEX search_entry_by_created ON search_entry(scope, created_at,
    slug);
CREATE INDEX search_entry_by_created_desc ON search_entry(scope,
    created_at DESC, slug);
CREATE INDEX search_entry_by_t0 ON search_entry(scope,
    (t0 IS NULL), t0, slug);
CREATE INDEX search_entry_by_t0_desc ON search_entry(scope,
    (t0 IS NULL), t0 DESC, slug);
CREATE INDEX search_entry_by_tdd ON search_entry(scope,
    (tdd IS NULL), tdd, slug);
CREATE INDEX search_entry_by_tdd_desc ON search_entry(scope,
    (tdd IS NULL), tdd DESC, slug);
CREATE INDEX search_entry_by_qa ON search_entry(scope,
    (qa_verdict IS NULL), qa_verdict, slug);
CREATE INDEX search_entry_by_qa_desc ON search_entry(scope,
    (qa_verdict IS NULL), qa_verdict DESC, slug);
CREATE INDEX search_entry_by_t_vis_front ON search_entry(scope,
    (t_vis_front IS NULL), t_vis_front, slug);
CREATE INDEX search_entry_by_t_vis_front_desc ON search_entry(scope,
    (t_vis_front IS NULL), t_vis_front DESC, slug);
CREATE INDEX search_entry_by_t_vis_back ON search_entry(scope,
    (t_vis_back IS NULL), t_vis_back, slug);
CREATE INDEX search_entry_by_t_vis_back_desc ON search_entry(scope,
    (t_vis_back IS NULL), t_vis_back DESC, slug);
CREATE INDEX search_entry_by_r_vis_front ON search_entry(scope,
    (r_vis_front IS NULL), r_vis_front, slug);
CREATE INDEX search_entry_by_r_vis_front_desc ON search_entry(scope,
    (r_vis_front IS NULL), r_vis_front DESC, slug);
CREATE INDEX search_entry_by_r_vis_back ON search_entry(scope,
    (r_vis_back IS NULL), r_vis_back, slug);
CREATE INDEX search_entry_by_r_vis_back_desc ON search_entry(scope,
    (r_vis_back IS NULL), r_vis_back DESC, slug);
CREATE INDEX search_entry_by_tdd_front ON search_entry(scope,
    (tdd_front IS NULL), tdd_front, slug);
CREATE INDEX search_entry_by_tdd_front_desc ON search_entry(scope,
    (tdd_front IS NULL), tdd_front DESC, slug);
CREATE INDEX search_entry_by_tdd_back ON search_entry(scope,
    (tdd_back IS NULL), tdd_back, slug);
CREATE INDEX search_entry_by_tdd_back_desc ON search_entry(scope,
    (tdd_back IS NULL), tdd_back DESC, slug);
CREATE INDEX search_entry_by_rdd_front ON search_entry(scope,
    (rdd_front IS NULL), rdd_front, slug);
CREATE INDEX search_entry_by_rdd_front_desc ON search_entry(scope,
    (rdd_front IS NULL), rdd_front DESC, slug);
CREATE INDEX search_entry_by_rdd_back ON search_entry(scope,
    (rdd_back IS NULL), rdd_back, slug);
CREATE INDEX search_entry_by_rdd_back_desc ON search_entry(scope,
    (rdd_back IS NULL), rdd_back DESC, slug);
CREATE INDEX search_entry_by_tdir_front ON search_entry(scope,
    (tdir_front IS NULL), tdir_front, slug);
CREATE INDEX search_entry_by_tdir_front_desc ON search_entry(scope,
    (tdir_front IS NULL), tdir_front DESC, slug);
CREATE INDEX search_entry_by_tdir_back ON search_entry(scope,
    (tdir_back IS NULL), tdir_back, slug);
CREATE INDEX search_entry_by_tdir_back_desc ON search_entry(scope,
    (tdir_back IS NULL), tdir_back DESC, slug);
CREATE INDEX search_entry_by_t_sol_front ON search_entry(scope,
    (t_sol_front IS NULL), t_sol_front, slug);
CREATE INDEX search_entry_by_t_sol_front_desc ON search_entry(scope,
    (t_sol_front IS NULL), t_sol_front DESC, slug);
CREATE INDEX search_entry_by_t_sol_back ON search_entry(scope,
    (t_sol_back IS NULL), t_sol_back, slug);
CREATE INDEX search_entry_by_t_sol_back_desc ON search_entry(scope,
    (t_sol_back IS NULL), t_sol_back DESC, slug);
CREATE INDEX search_entry_by_r_sol_front ON search_entry(scope,
    (r_sol_front IS NULL), r_sol_front, slug);
CREATE INDEX search_entry_by_r_sol_front_desc ON search_entry(scope,
    (r_sol_front IS NULL), r_sol_front DESC, slug);
CREATE INDEX search_entry_by_r_sol_back ON search_entry(scope,
    (r_sol_back IS NULL), r_sol_back, slug);
CREATE INDEX search_entry_by_r_sol_back_desc ON search_entry(scope,
    (r_sol_back IS NULL), r_sol_back DESC, slug);

-- The rebuild of a product's rows (0012's triggers, replaced here with
-- the same events and conditions): rows that are no longer there are
-- deleted, the others written only where a column differs (an upsert
-- whose update is skipped for an identical row), instead of deleting
-- and inserting both rows every time.  An audit's new QA run of the
-- version a row shows mostly stores the same verdict and numbers: the
-- row, the indexes above and the trigram index are then not written at
-- all (an update writes only the indexes of the columns it changes).

DROP TRIGGER search_version_insert;
CREATE TRIGGER search_version_insert AFTER INSERT ON product_version
BEGIN
	DELETE FROM search_entry WHERE product_id = NEW.product_id AND scope NOT IN
	    (SELECT scope FROM search_source WHERE product_id = NEW.product_id);
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = NEW.product_id
	ON CONFLICT (scope, slug) DO UPDATE SET
	    search_text = excluded.search_text,
	    mfr_slug = excluded.mfr_slug, mfr_name = excluded.mfr_name,
	    version_id = excluded.version_id, version = excluded.version,
	    name = excluded.name, type = excluded.type,
	    status = excluded.status, created_at = excluded.created_at,
	    qa_verdict = excluded.qa_verdict, t0 = excluded.t0,
	    tdd = excluded.tdd, t_vis_front = excluded.t_vis_front,
	    t_vis_back = excluded.t_vis_back,
	    r_vis_front = excluded.r_vis_front,
	    r_vis_back = excluded.r_vis_back,
	    tdd_front = excluded.tdd_front, tdd_back = excluded.tdd_back,
	    rdd_front = excluded.rdd_front, rdd_back = excluded.rdd_back,
	    tdir_front = excluded.tdir_front,
	    tdir_back = excluded.tdir_back,
	    t_sol_front = excluded.t_sol_front,
	    t_sol_back = excluded.t_sol_back,
	    r_sol_front = excluded.r_sol_front,
	    r_sol_back = excluded.r_sol_back,
	    n_versions = excluded.n_versions
	WHERE
	    search_entry.search_text IS NOT excluded.search_text OR
	    search_entry.mfr_slug IS NOT excluded.mfr_slug OR
	    search_entry.mfr_name IS NOT excluded.mfr_name OR
	    search_entry.version_id IS NOT excluded.version_id OR
	    search_entry.version IS NOT excluded.version OR
	    search_entry.name IS NOT excluded.name OR
	    search_entry.type IS NOT excluded.type OR
	    search_entry.status IS NOT excluded.status OR
	    search_entry.created_at IS NOT excluded.created_at OR
	    search_entry.qa_verdict IS NOT excluded.qa_verdict OR
	    search_entry.t0 IS NOT excluded.t0 OR
	    search_entry.tdd IS NOT excluded.tdd OR
	    search_entry.t_vis_front IS NOT excluded.t_vis_front OR
	    search_entry.t_vis_back IS NOT excluded.t_vis_back OR
	    search_entry.r_vis_front IS NOT excluded.r_vis_front OR
	    search_entry.r_vis_back IS NOT excluded.r_vis_back OR
	    search_entry.tdd_front IS NOT excluded.tdd_front OR
	    search_entry.tdd_back IS NOT excluded.tdd_back OR
	    search_entry.rdd_front IS NOT excluded.rdd_front OR
	    search_entry.rdd_back IS NOT excluded.rdd_back OR
	    search_entry.tdir_front IS NOT excluded.tdir_front OR
	    search_entry.tdir_back IS NOT excluded.tdir_back OR
	    search_entry.t_sol_front IS NOT excluded.t_sol_front OR
	    search_entry.t_sol_back IS NOT excluded.t_sol_back OR
	    search_entry.r_sol_front IS NOT excluded.r_sol_front OR
	    search_entry.r_sol_back IS NOT excluded.r_sol_back OR
	    search_entry.n_versions IS NOT excluded.n_versions;
END;

DROP TRIGGER search_version_status;
CREATE TRIGGER search_version_status AFTER UPDATE OF status
ON product_version
BEGIN
	DELETE FROM search_entry WHERE product_id = NEW.product_id AND scope NOT IN
	    (SELECT scope FROM search_source WHERE product_id = NEW.product_id);
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = NEW.product_id
	ON CONFLICT (scope, slug) DO UPDATE SET
	    search_text = excluded.search_text,
	    mfr_slug = excluded.mfr_slug, mfr_name = excluded.mfr_name,
	    version_id = excluded.version_id, version = excluded.version,
	    name = excluded.name, type = excluded.type,
	    status = excluded.status, created_at = excluded.created_at,
	    qa_verdict = excluded.qa_verdict, t0 = excluded.t0,
	    tdd = excluded.tdd, t_vis_front = excluded.t_vis_front,
	    t_vis_back = excluded.t_vis_back,
	    r_vis_front = excluded.r_vis_front,
	    r_vis_back = excluded.r_vis_back,
	    tdd_front = excluded.tdd_front, tdd_back = excluded.tdd_back,
	    rdd_front = excluded.rdd_front, rdd_back = excluded.rdd_back,
	    tdir_front = excluded.tdir_front,
	    tdir_back = excluded.tdir_back,
	    t_sol_front = excluded.t_sol_front,
	    t_sol_back = excluded.t_sol_back,
	    r_sol_front = excluded.r_sol_front,
	    r_sol_back = excluded.r_sol_back,
	    n_versions = excluded.n_versions
	WHERE
	    search_entry.search_text IS NOT excluded.search_text OR
	    search_entry.mfr_slug IS NOT excluded.mfr_slug OR
	    search_entry.mfr_name IS NOT excluded.mfr_name OR
	    search_entry.version_id IS NOT excluded.version_id OR
	    search_entry.version IS NOT excluded.version OR
	    search_entry.name IS NOT excluded.name OR
	    search_entry.type IS NOT excluded.type OR
	    search_entry.status IS NOT excluded.status OR
	    search_entry.created_at IS NOT excluded.created_at OR
	    search_entry.qa_verdict IS NOT excluded.qa_verdict OR
	    search_entry.t0 IS NOT excluded.t0 OR
	    search_entry.tdd IS NOT excluded.tdd OR
	    search_entry.t_vis_front IS NOT excluded.t_vis_front OR
	    search_entry.t_vis_back IS NOT excluded.t_vis_back OR
	    search_entry.r_vis_front IS NOT excluded.r_vis_front OR
	    search_entry.r_vis_back IS NOT excluded.r_vis_back OR
	    search_entry.tdd_front IS NOT excluded.tdd_front OR
	    search_entry.tdd_back IS NOT excluded.tdd_back OR
	    search_entry.rdd_front IS NOT excluded.rdd_front OR
	    search_entry.rdd_back IS NOT excluded.rdd_back OR
	    search_entry.tdir_front IS NOT excluded.tdir_front OR
	    search_entry.tdir_back IS NOT excluded.tdir_back OR
	    search_entry.t_sol_front IS NOT excluded.t_sol_front OR
	    search_entry.t_sol_back IS NOT excluded.t_sol_back OR
	    search_entry.r_sol_front IS NOT excluded.r_sol_front OR
	    search_entry.r_sol_back IS NOT excluded.r_sol_back OR
	    search_entry.n_versions IS NOT excluded.n_versions;
END;

DROP TRIGGER search_qa_run;
CREATE TRIGGER search_qa_run AFTER INSERT ON qa_run
WHEN EXISTS (SELECT 1 FROM search_entry WHERE version_id = NEW.version_id)
BEGIN
	DELETE FROM search_entry WHERE product_id = (SELECT product_id FROM product_version
	    WHERE id = NEW.version_id) AND scope NOT IN
	    (SELECT scope FROM search_source WHERE product_id = (SELECT product_id FROM product_version
	    WHERE id = NEW.version_id));
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = (SELECT product_id FROM product_version
	    WHERE id = NEW.version_id)
	ON CONFLICT (scope, slug) DO UPDATE SET
	    search_text = excluded.search_text,
	    mfr_slug = excluded.mfr_slug, mfr_name = excluded.mfr_name,
	    version_id = excluded.version_id, version = excluded.version,
	    name = excluded.name, type = excluded.type,
	    status = excluded.status, created_at = excluded.created_at,
	    qa_verdict = excluded.qa_verdict, t0 = excluded.t0,
	    tdd = excluded.tdd, t_vis_front = excluded.t_vis_front,
	    t_vis_back = excluded.t_vis_back,
	    r_vis_front = excluded.r_vis_front,
	    r_vis_back = excluded.r_vis_back,
	    tdd_front = excluded.tdd_front, tdd_back = excluded.tdd_back,
	    rdd_front = excluded.rdd_front, rdd_back = excluded.rdd_back,
	    tdir_front = excluded.tdir_front,
	    tdir_back = excluded.tdir_back,
	    t_sol_front = excluded.t_sol_front,
	    t_sol_back = excluded.t_sol_back,
	    r_sol_front = excluded.r_sol_front,
	    r_sol_back = excluded.r_sol_back,
	    n_versions = excluded.n_versions
	WHERE
	    search_entry.search_text IS NOT excluded.search_text OR
	    search_entry.mfr_slug IS NOT excluded.mfr_slug OR
	    search_entry.mfr_name IS NOT excluded.mfr_name OR
	    search_entry.version_id IS NOT excluded.version_id OR
	    search_entry.version IS NOT excluded.version OR
	    search_entry.name IS NOT excluded.name OR
	    search_entry.type IS NOT excluded.type OR
	    search_entry.status IS NOT excluded.status OR
	    search_entry.created_at IS NOT excluded.created_at OR
	    search_entry.qa_verdict IS NOT excluded.qa_verdict OR
	    search_entry.t0 IS NOT excluded.t0 OR
	    search_entry.tdd IS NOT excluded.tdd OR
	    search_entry.t_vis_front IS NOT excluded.t_vis_front OR
	    search_entry.t_vis_back IS NOT excluded.t_vis_back OR
	    search_entry.r_vis_front IS NOT excluded.r_vis_front OR
	    search_entry.r_vis_back IS NOT excluded.r_vis_back OR
	    search_entry.tdd_front IS NOT excluded.tdd_front OR
	    search_entry.tdd_back IS NOT excluded.tdd_back OR
	    search_entry.rdd_front IS NOT excluded.rdd_front OR
	    search_entry.rdd_back IS NOT excluded.rdd_back OR
	    search_entry.tdir_front IS NOT excluded.tdir_front OR
	    search_entry.tdir_back IS NOT excluded.tdir_back OR
	    search_entry.t_sol_front IS NOT excluded.t_sol_front OR
	    search_entry.t_sol_back IS NOT excluded.t_sol_back OR
	    search_entry.r_sol_front IS NOT excluded.r_sol_front OR
	    search_entry.r_sol_back IS NOT excluded.r_sol_back OR
	    search_entry.n_versions IS NOT excluded.n_versions;
END;

DROP TRIGGER search_qa_derived;
CREATE TRIGGER search_qa_derived AFTER INSERT ON qa_derived
WHEN EXISTS (SELECT 1 FROM search_entry e JOIN qa_run r
    ON r.version_id = e.version_id WHERE r.id = NEW.run_id)
BEGIN
	DELETE FROM search_entry WHERE product_id = (SELECT v.product_id FROM qa_run r
	    JOIN product_version v ON v.id = r.version_id WHERE r.id = NEW.run_id) AND scope NOT IN
	    (SELECT scope FROM search_source WHERE product_id = (SELECT v.product_id FROM qa_run r
	    JOIN product_version v ON v.id = r.version_id WHERE r.id = NEW.run_id));
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = (SELECT v.product_id FROM qa_run r
	    JOIN product_version v ON v.id = r.version_id WHERE r.id = NEW.run_id)
	ON CONFLICT (scope, slug) DO UPDATE SET
	    search_text = excluded.search_text,
	    mfr_slug = excluded.mfr_slug, mfr_name = excluded.mfr_name,
	    version_id = excluded.version_id, version = excluded.version,
	    name = excluded.name, type = excluded.type,
	    status = excluded.status, created_at = excluded.created_at,
	    qa_verdict = excluded.qa_verdict, t0 = excluded.t0,
	    tdd = excluded.tdd, t_vis_front = excluded.t_vis_front,
	    t_vis_back = excluded.t_vis_back,
	    r_vis_front = excluded.r_vis_front,
	    r_vis_back = excluded.r_vis_back,
	    tdd_front = excluded.tdd_front, tdd_back = excluded.tdd_back,
	    rdd_front = excluded.rdd_front, rdd_back = excluded.rdd_back,
	    tdir_front = excluded.tdir_front,
	    tdir_back = excluded.tdir_back,
	    t_sol_front = excluded.t_sol_front,
	    t_sol_back = excluded.t_sol_back,
	    r_sol_front = excluded.r_sol_front,
	    r_sol_back = excluded.r_sol_back,
	    n_versions = excluded.n_versions
	WHERE
	    search_entry.search_text IS NOT excluded.search_text OR
	    search_entry.mfr_slug IS NOT excluded.mfr_slug OR
	    search_entry.mfr_name IS NOT excluded.mfr_name OR
	    search_entry.version_id IS NOT excluded.version_id OR
	    search_entry.version IS NOT excluded.version OR
	    search_entry.name IS NOT excluded.name OR
	    search_entry.type IS NOT excluded.type OR
	    search_entry.status IS NOT excluded.status OR
	    search_entry.created_at IS NOT excluded.created_at OR
	    search_entry.qa_verdict IS NOT excluded.qa_verdict OR
	    search_entry.t0 IS NOT excluded.t0 OR
	    search_entry.tdd IS NOT excluded.tdd OR
	    search_entry.t_vis_front IS NOT excluded.t_vis_front OR
	    search_entry.t_vis_back IS NOT excluded.t_vis_back OR
	    search_entry.r_vis_front IS NOT excluded.r_vis_front OR
	    search_entry.r_vis_back IS NOT excluded.r_vis_back OR
	    search_entry.tdd_front IS NOT excluded.tdd_front OR
	    search_entry.tdd_back IS NOT excluded.tdd_back OR
	    search_entry.rdd_front IS NOT excluded.rdd_front OR
	    search_entry.rdd_back IS NOT excluded.rdd_back OR
	    search_entry.tdir_front IS NOT excluded.tdir_front OR
	    search_entry.tdir_back IS NOT excluded.tdir_back OR
	    search_entry.t_sol_front IS NOT excluded.t_sol_front OR
	    search_entry.t_sol_back IS NOT excluded.t_sol_back OR
	    search_entry.r_sol_front IS NOT excluded.r_sol_front OR
	    search_entry.r_sol_back IS NOT excluded.r_sol_back OR
	    search_entry.n_versions IS NOT excluded.n_versions;
END;

DROP TRIGGER search_bsdf_summary;
CREATE TRIGGER search_bsdf_summary AFTER INSERT ON bsdf_summary
WHEN EXISTS (SELECT 1 FROM search_entry WHERE version_id = NEW.version_id)
BEGIN
	DELETE FROM search_entry WHERE product_id = (SELECT product_id FROM product_version
	    WHERE id = NEW.version_id) AND scope NOT IN
	    (SELECT scope FROM search_source WHERE product_id = (SELECT product_id FROM product_version
	    WHERE id = NEW.version_id));
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = (SELECT product_id FROM product_version
	    WHERE id = NEW.version_id)
	ON CONFLICT (scope, slug) DO UPDATE SET
	    search_text = excluded.search_text,
	    mfr_slug = excluded.mfr_slug, mfr_name = excluded.mfr_name,
	    version_id = excluded.version_id, version = excluded.version,
	    name = excluded.name, type = excluded.type,
	    status = excluded.status, created_at = excluded.created_at,
	    qa_verdict = excluded.qa_verdict, t0 = excluded.t0,
	    tdd = excluded.tdd, t_vis_front = excluded.t_vis_front,
	    t_vis_back = excluded.t_vis_back,
	    r_vis_front = excluded.r_vis_front,
	    r_vis_back = excluded.r_vis_back,
	    tdd_front = excluded.tdd_front, tdd_back = excluded.tdd_back,
	    rdd_front = excluded.rdd_front, rdd_back = excluded.rdd_back,
	    tdir_front = excluded.tdir_front,
	    tdir_back = excluded.tdir_back,
	    t_sol_front = excluded.t_sol_front,
	    t_sol_back = excluded.t_sol_back,
	    r_sol_front = excluded.r_sol_front,
	    r_sol_back = excluded.r_sol_back,
	    n_versions = excluded.n_versions
	WHERE
	    search_entry.search_text IS NOT excluded.search_text OR
	    search_entry.mfr_slug IS NOT excluded.mfr_slug OR
	    search_entry.mfr_name IS NOT excluded.mfr_name OR
	    search_entry.version_id IS NOT excluded.version_id OR
	    search_entry.version IS NOT excluded.version OR
	    search_entry.name IS NOT excluded.name OR
	    search_entry.type IS NOT excluded.type OR
	    search_entry.status IS NOT excluded.status OR
	    search_entry.created_at IS NOT excluded.created_at OR
	    search_entry.qa_verdict IS NOT excluded.qa_verdict OR
	    search_entry.t0 IS NOT excluded.t0 OR
	    search_entry.tdd IS NOT excluded.tdd OR
	    search_entry.t_vis_front IS NOT excluded.t_vis_front OR
	    search_entry.t_vis_back IS NOT excluded.t_vis_back OR
	    search_entry.r_vis_front IS NOT excluded.r_vis_front OR
	    search_entry.r_vis_back IS NOT excluded.r_vis_back OR
	    search_entry.tdd_front IS NOT excluded.tdd_front OR
	    search_entry.tdd_back IS NOT excluded.tdd_back OR
	    search_entry.rdd_front IS NOT excluded.rdd_front OR
	    search_entry.rdd_back IS NOT excluded.rdd_back OR
	    search_entry.tdir_front IS NOT excluded.tdir_front OR
	    search_entry.tdir_back IS NOT excluded.tdir_back OR
	    search_entry.t_sol_front IS NOT excluded.t_sol_front OR
	    search_entry.t_sol_back IS NOT excluded.t_sol_back OR
	    search_entry.r_sol_front IS NOT excluded.r_sol_front OR
	    search_entry.r_sol_back IS NOT excluded.r_sol_back OR
	    search_entry.n_versions IS NOT excluded.n_versions;
END;
