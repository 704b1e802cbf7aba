#!/bin/sh
# t_audit_threads.sh - 'transreg audit' on one thread and on several gives
# the same rows (text and --json), the same summary and exit code, and
# stores the same runs (every column but the id and the time), in the
# same order; an audit that meets a version it cannot load stops there
# on any thread count, with the versions before it stored and none
# after; bad thread counts are usage errors.
. tests/cli/lib.sh
fx=$TR_TOP/../shared/fixtures/bsdf-xml
db=$(newdb)
tr --db "$db" init

# Nine products of three kinds (goniophotometer + sphere, Klems BSDF XML
# files, a tensor tree), more than 2 x 3 so that the ring of slots of a
# 3-thread audit wraps; two of them fail a check.
i=1
while [ "$i" -le 6 ]; do
	mkdir -p "$T/p$i"
	cp -R "$EX/." "$T/p$i/"
	sed "s/\"lumen-sandwich-70\"/\"panel-$i\"/" "$EX/manifest.json" \
	    >"$T/p$i/manifest.json"
	i=$((i + 1))
done
bsdf_product "$T/x1" "$fx/ec60.xml" ec60
bsdf_product "$T/x2" "$fx/testBSDF-TensorTree3.xml" tree3
bsdf_product "$T/x3" "$fx/blinds30.xml" blinds30
tr --db "$db" submit --no-check "$T"/p*/manifest.json "$T"/x*/manifest.json
check "nine products stored" [ "$rc" -eq 0 ]
nv=$(dbsql "$db" "SELECT count(*) FROM product_version")
check "nine versions" [ "$nv" = 9 ]

# runs FROM: the stored runs with an id above FROM, in id order, without
# their id and time; their results and derived quantities the same way.
runs() {
	dbsql "$db" "SELECT version_id, ruleset, profile, params_json,
	    derived_json, verdict, actor FROM qa_run WHERE id > $1 ORDER BY id"
	dbsql "$db" "SELECT q.version_id, r.seq, r.check_name, r.rule_version,
	    r.verdict, r.reason, r.metrics_json FROM qa_result r
	    JOIN qa_run q ON q.id = r.run_id WHERE q.id > $1
	    ORDER BY q.id, r.seq"
	dbsql "$db" "SELECT q.version_id, d.t0, d.tdd FROM qa_derived d
	    JOIN qa_run q ON q.id = d.run_id WHERE q.id > $1 ORDER BY q.id"
}
last_run() {
	dbsql "$db" "SELECT coalesce(max(id), 0) FROM qa_run"
}

for mode in text json; do
	opt=
	[ "$mode" = json ] && opt=--json
	for t in 1 2 3 5; do
		before=$(last_run)
		tr --db "$db" audit $opt --threads "$t"
		echo "rc=$rc" >>"$T/out"
		cp "$T/out" "$T/$mode-$t.out"
		cp "$T/err" "$T/$mode-$t.err"
		runs "$before" >"$T/$mode-$t.runs"
		[ "$t" = 1 ] && nr=$(dbsql "$db" "SELECT count(*) FROM qa_run
		    WHERE id > $before") && nres=$(dbsql "$db" "SELECT count(*)
		    FROM qa_result r JOIN qa_run q ON q.id = r.run_id
		    WHERE q.id > $before")
	done
	check "$mode: nine rows" [ "$(grep -c 'panel-\|ec60\|tree3\|blinds30' \
	    "$T/$mode-1.out")" = 9 ]
	check "$mode: two versions fail" grep -q '^rc=1$' "$T/$mode-1.out"
	check "$mode: nine runs stored" [ "$nr" = 9 ]
	check "$mode: each with nine results" [ "$nres" = 81 ]
	check "$mode: the results carry metrics" \
	    grep -q '"n_samples":' "$T/$mode-1.runs"
	for t in 2 3 5; do
		check "$mode: $t threads print what 1 prints" \
		    cmp -s "$T/$mode-1.out" "$T/$mode-$t.out"
		check "$mode: $t threads summarise as 1" \
		    cmp -s "$T/$mode-1.err" "$T/$mode-$t.err"
		check "$mode: $t threads store the runs 1 stores" \
		    cmp -s "$T/$mode-1.runs" "$T/$mode-$t.runs"
	done
done
dbsql "$db" "SELECT p.slug FROM product p JOIN product_version v
    ON v.product_id = p.id ORDER BY p.slug" >"$T/slugs"
sed -n 's/^\([a-z0-9-]*\)@1 .*/\1/p' "$T/text-1.out" >"$T/rows"
check "the rows are in the registry's order (by slug)" \
    cmp -s "$T/slugs" "$T/rows"

# TRANSREG_THREADS is the default; --threads wins over it.
before=$(last_run)
TRANSREG_THREADS=4 tr --db "$db" audit --json
echo "rc=$rc" >>"$T/out"
check "TRANSREG_THREADS=4: the same rows" cmp -s "$T/json-1.out" "$T/out"
runs "$before" >"$T/env.runs"
check "TRANSREG_THREADS=4: the same runs" cmp -s "$T/json-1.runs" "$T/env.runs"
TRANSREG_THREADS=0 tr --db "$db" audit --threads 2 --json
echo "rc=$rc" >>"$T/out"
check "--threads wins over TRANSREG_THREADS" cmp -s "$T/json-1.out" "$T/out"

# A failing profile: the exit code and rows are the same on 4 threads.
printf '{ "profile": "strict", "parameters": { "rel_unc": 0.05 } }\n' \
    >"$T/strict.json"
tr --db "$db" audit --json --profile "$T/strict.json" --threads 1
cp "$T/out" "$T/strict-1.out"
rc1=$rc
tr --db "$db" audit --json --profile "$T/strict.json" --threads 4
check "a failing profile exits 1 on one thread" [ "$rc1" -eq 1 ]
check "and on four" [ "$rc" -eq 1 ]
check "with the same rows" cmp -s "$T/strict-1.out" "$T/out"

# Bad thread counts.
for bad in 0 65 x -1 ""; do
	tr --db "$db" audit --threads "$bad"
	check "--threads '$bad' is a usage error" [ "$rc" -eq 2 ]
done
TRANSREG_THREADS=abc tr --db "$db" audit
check "TRANSREG_THREADS=abc is a usage error" [ "$rc" -eq 2 ]
check "naming the variable" grep -q "TRANSREG_THREADS: 'abc'" "$T/err"

# A version that cannot be loaded (one incidence's values cut to a byte;
# SQLite only: the registry's triggers have to go first).  Every thread
# count stops at it with the same error, the versions before it audited.
if is_pg "$db"; then
	skip "a version that cannot be loaded stops the audit" "SQLite only"
else
	bad=$(dbsql "$db" "SELECT v.id FROM product_version v JOIN product p
	    ON p.id = v.product_id WHERE p.slug = 'panel-3'")
	dbsql "$db" "DROP TRIGGER incidence_noupdate; UPDATE incidence
	    SET value = x'00' WHERE id = (SELECT i.id FROM incidence i
	    JOIN measurement_set m ON m.id = i.set_id
	    WHERE m.version_id = $bad ORDER BY i.id LIMIT 1)"
	for t in 1 2 3; do
		before=$(last_run)
		tr --db "$db" audit --threads "$t"
		echo "rc=$rc" >>"$T/out"
		cp "$T/out" "$T/bad-$t.out"
		cp "$T/err" "$T/bad-$t.err"
		runs "$before" >"$T/bad-$t.runs"
		dbsql "$db" "SELECT count(*) FROM qa_run WHERE id > $before" \
		    >"$T/bad-$t.n"
	done
	check "a version that cannot be loaded fails the audit" \
	    grep -q '^rc=1$' "$T/bad-1.out"
	check "with a message" grep -q 'stored array has 1 bytes' "$T/bad-1.err"
	check "the four versions before it are stored" \
	    [ "$(cat "$T/bad-1.n")" = 4 ]
	for t in 2 3; do
		check "$t threads stop at the same version" \
		    cmp -s "$T/bad-1.out" "$T/bad-$t.out"
		check "$t threads give the same error" \
		    cmp -s "$T/bad-1.err" "$T/bad-$t.err"
		check "$t threads store the same runs, none after it" \
		    cmp -s "$T/bad-1.runs" "$T/bad-$t.runs"
	done
fi
finish
