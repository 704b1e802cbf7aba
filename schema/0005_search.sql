-- 0005_search.sql - the derived quantities the catalog searches on, as
-- numbers: T(0) (T_dh at normal incidence) and T_dd of each QA run, one
-- row per run, written with the run.  NULL when the run could not derive
-- the quantity.  Append-only, like the runs.  Runs stored before this
-- migration are filled in from their derived_json.

CREATE TABLE qa_derived (
	run_id		INTEGER PRIMARY KEY REFERENCES qa_run(id),
	t0		REAL,
	tdd		REAL
);

INSERT INTO qa_derived (run_id, t0, tdd)
SELECT id, CAST(json_extract(derived_json, '$.t_normal.value') AS REAL),
    CAST(json_extract(derived_json, '$.t_dd.value') AS REAL) FROM qa_run;

CREATE INDEX qa_derived_t0 ON qa_derived(t0);
CREATE INDEX qa_derived_tdd ON qa_derived(tdd);

CREATE TRIGGER qa_derived_noupdate BEFORE UPDATE ON qa_derived
BEGIN SELECT RAISE(ABORT, 'QA runs are append-only'); END;
CREATE TRIGGER qa_derived_nodelete BEFORE DELETE ON qa_derived
BEGIN SELECT RAISE(ABORT, 'QA runs are append-only'); END;
