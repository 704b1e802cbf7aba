-- 0002_qa.sql - stored QA runs.  A run is one execution of the rule set
-- over one product version; re-running under new rules adds a run and
-- keeps the old ones.  Metrics, tables and derived quantities are JSON
-- documents (docs/qa.md); runs are append-only.

CREATE TABLE qa_run (
	id		INTEGER PRIMARY KEY,
	version_id	INTEGER NOT NULL REFERENCES product_version(id),
	ruleset		TEXT NOT NULL,		-- e.g. "transreg-qa/1"
	profile		TEXT NOT NULL,
	params_json	TEXT NOT NULL,
	derived_json	TEXT NOT NULL,
	verdict		TEXT NOT NULL CHECK (verdict IN
			    ('pass', 'warn', 'fail', 'not-applicable')),
	actor		TEXT NOT NULL,
	created_at	TEXT NOT NULL
);

CREATE TABLE qa_result (
	id		INTEGER PRIMARY KEY,
	run_id		INTEGER NOT NULL REFERENCES qa_run(id),
	seq		INTEGER NOT NULL,
	check_name	TEXT NOT NULL,
	rule_version	INTEGER NOT NULL,
	verdict		TEXT NOT NULL CHECK (verdict IN
			    ('pass', 'warn', 'fail', 'not-applicable')),
	reason		TEXT NOT NULL,
	metrics_json	TEXT NOT NULL,
	UNIQUE (run_id, seq)
);

CREATE INDEX qa_run_version ON qa_run(version_id);
CREATE INDEX qa_result_run ON qa_result(run_id);

CREATE TRIGGER qa_run_noupdate BEFORE UPDATE ON qa_run
BEGIN SELECT RAISE(ABORT, 'QA runs are append-only'); END;
CREATE TRIGGER qa_run_nodelete BEFORE DELETE ON qa_run
BEGIN SELECT RAISE(ABORT, 'QA runs are append-only'); END;
CREATE TRIGGER qa_result_noupdate BEFORE UPDATE ON qa_result
BEGIN SELECT RAISE(ABORT, 'QA runs are append-only'); END;
CREATE TRIGGER qa_result_nodelete BEFORE DELETE ON qa_result
BEGIN SELECT RAISE(ABORT, 'QA runs are append-only'); END;
