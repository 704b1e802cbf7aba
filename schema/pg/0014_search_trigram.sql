-- 0014_search_trigram.sql - a trigram index over the search table's text
-- (PostgreSQL dialect of schema/0014_search_trigram.sql, whose comment
-- says what it is for): a GIN index of pg_trgm over
-- lower(search_text), the expression db/search.c matches with LIKE, so
-- that PostgreSQL finds the candidate rows of a text of three
-- characters or more from the index and applies the LIKE to them
-- (recheck): the same answers and counts as the scan.  The index is
-- PostgreSQL's to keep, in the same transaction as every row written;
-- without GIN's pending list (fastupdate = off), whose rows a search
-- would read one by one until a vacuum merged them: the planner then
-- prefers the scan (rows are written at the pace of submits and
-- reviews, and 0014's refresh writes only rows that change).
--
-- pg_trgm is a trusted extension (PostgreSQL 13 and later: a user with
-- CREATE on the database may create it; Debian's postgresql package
-- installs it).  When it cannot be created, the migration still
-- applies, with a warning, and the text search scans as before; once
-- the extension is there, the index can be made by hand:
--   CREATE INDEX search_entry_trgm ON search_entry
--       USING gin (lower(search_text) gin_trgm_ops) WITH (fastupdate = off);

DO $$
BEGIN
	BEGIN
		CREATE EXTENSION IF NOT EXISTS pg_trgm;
	EXCEPTION WHEN OTHERS THEN
		RAISE WARNING 'transreg schema 0014: cannot create the '
		    'extension pg_trgm (%); the catalog''s text search '
		    'reads every row (correct, but slower)', SQLERRM;
	END;
	IF EXISTS (SELECT 1 FROM pg_extension WHERE extname = 'pg_trgm') THEN
		EXECUTE 'CREATE INDEX search_entry_trgm ON search_entry '
		    'USING gin (lower(search_text) gin_trgm_ops) '
		    'WITH (fastupdate = off)';
	END IF;
END
$$;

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

-- The rebuild of a product's rows (0012's tr_search_refresh, which the
-- triggers call): rows that are no longer there are deleted, the others
-- written only when they differ (an upsert whose update is skipped for
-- an identical row), instead of deleting and inserting both rows every
-- time: an audit's new QA run of the version a row shows mostly stores
-- the same verdict and numbers, and then nothing is written.
CREATE OR REPLACE FUNCTION tr_search_refresh(pid BIGINT) RETURNS void
LANGUAGE sql AS $$
	DELETE FROM search_entry WHERE product_id = pid AND scope NOT IN
	    (SELECT scope FROM search_source WHERE product_id = pid);
	INSERT INTO search_entry SELECT * FROM search_source
	    WHERE product_id = pid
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
	WHERE (search_entry.*) IS DISTINCT FROM (excluded.*);
$$;
