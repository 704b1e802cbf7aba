-- 0005_search.sql - the derived quantities the catalog searches on
-- (PostgreSQL dialect of schema/0005_search.sql): T(0) and T_dd of each
-- QA run as numbers, one row per run, append-only.  Runs stored before
-- this migration are filled in from their derived_json.

CREATE TABLE qa_derived (
	run_id		BIGINT PRIMARY KEY REFERENCES qa_run(id),
	t0		DOUBLE PRECISION,
	tdd		DOUBLE PRECISION
);

INSERT INTO qa_derived (run_id, t0, tdd)
SELECT id, (derived_json::jsonb #>> '{t_normal,value}')::double precision,
    (derived_json::jsonb #>> '{t_dd,value}')::double precision FROM qa_run;

CREATE INDEX qa_derived_t0 ON qa_derived(t0);
CREATE INDEX qa_derived_tdd ON qa_derived(tdd);

CREATE TRIGGER qa_derived_noupdate BEFORE UPDATE ON qa_derived
FOR EACH ROW EXECUTE FUNCTION tr_refuse('QA runs are append-only');
CREATE TRIGGER qa_derived_nodelete BEFORE DELETE ON qa_derived
FOR EACH ROW EXECUTE FUNCTION tr_refuse('QA runs are append-only');
CREATE TRIGGER qa_derived_notruncate BEFORE TRUNCATE ON qa_derived
FOR EACH STATEMENT EXECUTE FUNCTION tr_refuse('QA runs are append-only');
