-- 0014_search_trigram.sql - a trigram index over the search table's text
-- (search_entry.search_text, schema 0012), for the catalog's text search
-- (db/search.c; docs/performance.md, "Scale").
--
-- A text search is a LIKE of '%text%' over search_text, which no B-tree
-- index can answer: every row of the scope was read.  search_trgm is an
-- FTS5 table with the trigram tokenizer (SQLite 3.34 and later), one row
-- per search_entry row, rowid product_id * 2 + scope.  A text of three
-- characters or more is first looked up there as a phrase (the rows that
-- hold every trigram of it, in order: each row holding the text is among
-- them, as the tokenizer folds case for every letter, a superset of
-- LIKE's ASCII folding); the exact LIKE of before is then applied to
-- those candidates, so that the answers, and the counts, stay the same.
-- Shorter texts have no trigram and are matched by the scan.
--
-- search_entry's rows are rebuilt by the triggers of 0012 (deleted and
-- inserted again); the triggers below follow every row written,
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

CREATE TRIGGER search_trgm_update AFTER UPDATE ON search_entry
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
