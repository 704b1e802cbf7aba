# t_product_page.sh - the product page (/products/SLUG) takes its numbers
# (T(0), T_dd, R_dh, the QA verdict) from the version's latest stored QA
# run when that run is this build's (server/html.c, overview_numbers;
# app/version.c, tr_app_page_numbers_stored), else from a QA run: its
# bytes must be those of a server that always runs the checks
# (TRANSREG_PAGE_STORED_QA=off).  Two servers on one registry, one each
# way, and every page compared byte for byte: the example (sphere and
# gonio), a darker copy, a BSDF XML product (LBNL's fixture); a version
# whose latest run is of an older rule set, one under another profile
# ('check --profile'), one under a profile labelled "default" with other
# parameters, a version stored in SQL without any run; then runs put in
# by SQL that claim to be this build's: one with a T(0) far from the
# real one (the stored path is taken: the page shows it, the other
# server the real one) and one exactly on a rounding boundary of the
# page's 4 decimals (the stored path must not be taken).  The example's
# T(0), T_dd and R_dh as the page shows them are also checked against
# 'check --json' of its files.
. tests/cli/lib.sh
fx=$TR_TOP/../shared/fixtures/bsdf-xml
db=$(newdb)
spid=
spid2=
trap 'for p in $spid $spid2; do kill "$p" 2>/dev/null; wait "$p"; done;
    rm -rf "$T"' EXIT
P=lumen-sandwich-70

tr --db "$db" init
tr --db "$db" token create --role reviewer --name rev
REV=$(cat "$T/out")
check "a reviewer's token" [ -n "$REV" ]

dark_product "$T/dark"
bsdf_product "$T/xml" "$fx/2011-SA1.XML" sa1 "SA1 Blind"
# Products with one version each, to get runs put in by SQL.
for s in far-panel edge-panel strict-panel param-panel; do
	mkdir "$T/$s"
	cp -R "$EX"/* "$T/$s/"
	jq ".product.slug = \"$s\"" "$EX/manifest.json" >"$T/$s/manifest.json"
done
tr --db "$db" submit "$EX/manifest.json" "$T/dark/manifest.json" \
    "$T/xml/manifest.json" "$T/far-panel/manifest.json" \
    "$T/edge-panel/manifest.json" "$T/strict-panel/manifest.json" \
    "$T/param-panel/manifest.json"
check "seven products submitted" [ "$rc" -eq 0 ]
tr --db "$db" submit "$EX/manifest.json"
check "$P@2 submitted" [ "$rc" -eq 0 ]

# The latest run of SLUG@VERSION: its id, and its version's id.
run_of() {
	dbsql "$db" "SELECT max(q.id) FROM qa_run q JOIN product_version v ON
	    v.id = q.version_id JOIN product p ON p.id = v.product_id WHERE
	    p.slug = '$1' AND v.version = $2"
}
# add_run SLUG VERSION RULESET DERIVED-JSON: a copy of its latest run
# and results, stored in SQL with that ruleset and derived values.
add_run() {
	ar_old=$(run_of "$1" "$2")
	ar_d=$(printf '%s' "$4" | sed "s/'/''/g")
	dbsql "$db" "INSERT INTO qa_run (version_id, ruleset, profile,
	    params_json, derived_json, verdict, actor, created_at) SELECT
	    version_id, '$3', profile, params_json, '$ar_d', verdict, 'sql',
	    created_at FROM qa_run WHERE id = $ar_old"
	ar_new=$(run_of "$1" "$2")
	dbsql "$db" "INSERT INTO qa_result (run_id, seq, check_name,
	    rule_version, verdict, reason, metrics_json) SELECT $ar_new, seq,
	    check_name, rule_version, verdict, reason, metrics_json FROM
	    qa_result WHERE run_id = $ar_old"
	[ "$ar_new" -gt "$ar_old" ]
}
derived_of() {
	dbsql "$db" "SELECT derived_json FROM qa_run WHERE id = $(run_of "$1" "$2")"
}
ruleset=$(dbsql "$db" "SELECT ruleset FROM qa_run WHERE id = $(run_of "$P" 1)")
check "the runs stored are this build's rule set ($ruleset)" \
    [ "$ruleset" = "transreg-qa/$(sed -n \
    's/^#define TR_QA_RULESET_VERSION[^0-9]*\([0-9]*\).*/\1/p' \
    "$TR_TOP/qa/qa.h")" ]

# P@2: its latest run of an older rule set, with a T(0) of 0.9 that must
# not be shown.
d=$(derived_of "$P" 2 | jq -c '.t_normal.value = 0.9')
check "$P@2: a run of rule set transreg-qa/1 added" \
    add_run "$P" 2 "transreg-qa/1" "$d"
# Another profile; a profile called "default" with other parameters.
printf '{ "profile": "strict", "parameters": { "rel_unc": 0.05 } }\n' \
    >"$T/strict.json"
printf '{ "profile": "default", "parameters": { "rel_unc": 0.05 } }\n' \
    >"$T/fake-default.json"
tr --db "$db" check --profile "$T/strict.json" strict-panel@1
check "strict-panel@1: a run under profile strict stored" \
    [ "$(dbsql "$db" "SELECT profile FROM qa_run WHERE id = \
    $(run_of strict-panel 1)")" = strict ]
tr --db "$db" check --profile "$T/fake-default.json" param-panel@1
check "param-panel@1: a run labelled default with other parameters" \
    [ "$(dbsql "$db" "SELECT profile FROM qa_run WHERE id = \
    $(run_of param-panel 1)")" = default ]
# This build's rule set, but a T(0) of 0.7777 (the real one is 0.24):
# the stored path shows it, which proves it is taken.
d=$(derived_of far-panel 1 | jq -c '.t_normal.value = 0.7777')
check "far-panel@1: a run with T(0) 0.7777 added" \
    add_run far-panel 1 "$ruleset" "$d"
# T(0) stored as 0.12345, on the boundary of two 4-decimal roundings:
# the real value could round either way, so the checks must run.
d=$(derived_of edge-panel 1 | jq -c '.t_normal.value = 0.12345')
check "edge-panel@1: a run with T(0) 0.12345 added" \
    add_run edge-panel 1 "$ruleset" "$d"
# A version stored in SQL, behind transreg's back: no QA run.
sql_version "$db"
check "old-panel@1 has no QA run" [ -z "$(run_of old-panel 1)" ]

"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 \
    >"$T/serve.out" 2>"$T/serve.err" &
spid=$!
wait_listen "$T/serve.out" "$spid"
A=$B
TRANSREG_PAGE_STORED_QA=off "$TRANSREG_BIN" --db "$db" serve \
    --listen 127.0.0.1:0 --threads 2 >"$T/serve2.out" 2>"$T/serve2.err" &
spid2=$!
wait_listen "$T/serve2.out" "$spid2"
C=$B
check "both servers announce their ports" [ -n "$A" -a -n "$C" ]
[ -n "$A" -a -n "$C" ] || finish

# page BASE SLUG OUT: the page as the reviewer sees it; "CODE" in OUT.code.
page() {
	curl -s -o "$3" -w '%{http_code}' --max-time 120 \
	    -H "Authorization: Bearer $REV" "$1/products/$2" >"$3.code"
}
# same SLUG: the page, twice from each server (the second from the
# worker's kept numbers, or another worker), byte for byte.
same() {
	page "$A" "$1" "$T/a-$1"
	page "$C" "$1" "$T/c-$1"
	page "$A" "$1" "$T/a2-$1"
	page "$C" "$1" "$T/c2-$1"
	check "$1: the page is the same bytes from both servers ($(cat \
	    "$T/a-$1.code"), $(wc -c <"$T/a-$1") bytes)" sh -c "
	    cmp -s '$T/a-$1' '$T/c-$1' && cmp -s '$T/a-$1' '$T/a2-$1' &&
	    cmp -s '$T/a-$1' '$T/c2-$1' &&
	    cmp -s '$T/a-$1.code' '$T/c-$1.code'"
}
for s in "$P" dark-panel sa1 strict-panel param-panel edge-panel old-panel; do
	same "$s"
done
for s in "$P" dark-panel sa1 strict-panel param-panel edge-panel; do
	check "$s: the page is 200" [ "$(cat "$T/a-$s.code")" = 200 ]
done

# The numbers the page shows, as "T0 TDD RDH".
shown() {
	sed -n 's|^<dt>T(0)</dt><dd>\(.*\)</dd>$|\1|p;
	    s|^<dt>T<sub>dd</sub></dt><dd>\(.*\)</dd>$|\1|p;
	    s|^<dt>R<sub>dh</sub></dt><dd>\(.*\)</dd>$|\1|p' "$1" |
	    command tr '\n' ' '
}
# The example's numbers against 'check --json' of its files.
tr check --files "$EX/manifest.json" --json
jq -r '.derived | [.t_normal.value, .t_dd.value, .r_dh.value] |
    map(tostring) | join(" ")' "$T/out" |
    awk '{ printf "%.4f %.4f %.4f \n", $1, $2, $3 }' >"$T/want"
shown "$T/a-$P" >"$T/got"
echo >>"$T/got"
check "$P: T(0), T_dd and R_dh of the page are those of check --json ($(cat \
    "$T/want"))" cmp -s "$T/want" "$T/got"
check "$P@2: the older rule set's T(0) 0.9 is not shown" \
    sh -c "! grep -q '<dd>0.9000</dd>' '$T/a-$P'"

# far-panel: the stored run is read (0.7777), the other server runs the
# checks (0.2400); the rest of the page is the same.
page "$A" far-panel "$T/a-far"
page "$C" far-panel "$T/c-far"
check "far-panel: the stored path shows the stored T(0) 0.7777" \
    grep -q '^<dt>T(0)</dt><dd>0.7777</dd>$' "$T/a-far"
check "far-panel: the checks give the real T(0) 0.2400" \
    grep -q '^<dt>T(0)</dt><dd>0.2400</dd>$' "$T/c-far"
check "far-panel: nothing else differs" sh -c "sed 's/0.7777/0.2400/' \
    '$T/a-far' | cmp -s - '$T/c-far'"
check "edge-panel: the boundary value 0.1234/0.1235 is not shown" \
    grep -q '^<dt>T(0)</dt><dd>0.2400</dd>$' "$T/a-edge-panel"
finish
