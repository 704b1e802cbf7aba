#!/bin/sh
# scale.sh - the registry at scale (make bench-scale; issue 17, item 3).
# Usage: sh bench/scale.sh BUILD
#   Generates a SQLite registry of SCALE_PRODUCTS products (default
#   10 000) of 5 versions each, then serves it ('transreg serve
#   --threads 4') and measures, with wrk at 16 connections for
#   SCALE_SECONDS (default 10) each: the product search of the JSON API
#   (a wrk Lua script cycling through text, manufacturer, type, T(0)
#   range and sorted queries), a product's JSON (random products), and
#   a product's catalog page (random products: the numbers of each from
#   its version's stored QA run); p50/p90/p99 against the goals (search p99 below
#   10 ms, product page p99 below 50 ms).  Then 'transreg audit' on a
#   registry of a tenth of the products and on the whole one (time per
#   version: linear means the same), and the database size per product
#   and per version.  SCALE_KEEP=FILE keeps a copy of the generated
#   registry there.
#
# The registry: NT (20) template products, each submitted 5 times with
# 'transreg submit' (QA runs, so every run and result is real), from a
# cut of the example product: the sphere curve and 3 of its BTDF
# incidences, every value scaled by a factor of the template (0.6..1.36,
# so that T(0) and T_dd vary); versions 1-4 approved, 1 withdrawn
# (superseded by 2), 5 left submitted; 4 manufacturers, 6 product types.
# Then every row of a template's versions (versions, provenance, raw
# files, measurements, sphere curves, QA runs, results, derived values,
# review events) is copied in SQL (sqlite3) SCALE_PRODUCTS/NT - 1 times
# under new ids and slugs 'scale-NNNNN'; each copy's manifest names its
# own slug.  The copies are what the server reads and they are
# consistent for it (ids, foreign keys, statuses, QA), but two things of
# a copy are the template's: the SHA-256 of its rewritten manifest (and
# its content hash), and its audit trail (the copies add no audit_log
# rows): 'transreg verify' is not expected to pass on this registry.  The
# search table (schema 0012) and its trigram index (0014) are filled by
# the registry's own triggers as the rows are copied; the script checks
# the table against the listing's definition (the view search_source)
# and the index against the table after the copy.
#
# Needs wrk, sqlite3, jq and curl (sh tools/deps.sh bench).
set -eu

if [ $# -ne 1 ]; then
	echo "usage: sh bench/scale.sh BUILD" >&2
	exit 2
fi
build=$1
tr=$build/transreg
top=$(cd "$(dirname "$0")/.." && pwd)
LC_ALL=C
export LC_ALL

NPROD=${SCALE_PRODUCTS:-10000}
SECS=${SCALE_SECONDS:-10}
NT=20
NV=5
CONNS=16
THREADS=4

fail() {
	echo "bench scale: $*" >&2
	exit 1
}

[ -x "$tr" ] || fail "'$tr' is not built (make $tr)"
for p in wrk sqlite3 jq curl; do
	command -v "$p" >/dev/null 2>&1 ||
	    fail "'$p' is missing (sh tools/deps.sh bench)"
done
[ $((NPROD % NT)) -eq 0 ] && [ "$NPROD" -ge $((NT * 10)) ] ||
    fail "SCALE_PRODUCTS must be a multiple of $NT, at least $((NT * 10))"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/transreg-scale.XXXXXX")
spid=
cleanup() {
	[ -n "$spid" ] && kill "$spid" 2>/dev/null && wait "$spid" 2>/dev/null
	rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

now() {
	date +%s.%N
}
elapsed() {	# elapsed T0: seconds since T0
	awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.3f\n", b - a }'
}

ex=$top/examples/lumen-sandwich-70
types="translucent-panel fritted-glazing fabric film diffusing-glazing other"

# ---- the templates ------------------------------------------------
# template T: its directory with the data scaled by 0.6 + 0.04 (T - 1)
# and manifests m1..m5.json (the note names the version).
template() {
	t=$1
	d=$tmp/tpl/$t
	mkdir -p "$d/btdf"
	f=$(awk -v t="$t" 'BEGIN { printf "%.2f", 0.6 + 0.04 * (t - 1) }')
	awk -v f="$f" -F, '/^#/ || /^theta/ { print; next }
	    { printf "%s,%.6f,%.6f\n", $1, $2 * f, $3 * f }' \
	    "$ex/sphere.csv" >"$d/sphere.csv"
	for b in t00-c0 t30-c0 t60-c0; do
		awk -v f="$f" '/^#/ { print; next }
		    { printf "%s %s %.6f\n", $1, $2, $3 * f }' \
		    "$ex/btdf/$b.txt" >"$d/btdf/$b.txt"
	done
	slug=$(printf 'scale-%05d' "$t")
	m=$(( (t - 1) % 4 + 1 ))
	ty=$(echo "$types" | awk -v i=$(( (t - 1) % 6 + 1 )) '{ print $i }')
	v=1
	while [ "$v" -le "$NV" ]; do
		jq --arg s "$slug" --arg n "Scale Panel $t (T x $f)" \
		    --arg ty "$ty" --arg ms "scale-maker-$m" \
		    --arg mn "Scale Maker $m" --arg note "version $v" '
		    .product.slug = $s | .product.name = $n |
		    .product.type = $ty | .manufacturer.slug = $ms |
		    .manufacturer.name = $mn | .note = $note |
		    .measurements |= [(.[0] | .files = ["btdf/t00-c0.txt",
			"btdf/t30-c0.txt", "btdf/t60-c0.txt"]), .[2]]' \
		    "$ex/manifest.json" >"$d/m$v.json"
		v=$((v + 1))
	done
}

# mkreg DB N: the registry of N products.
mkreg() {
	mdb=$1
	n=$2
	"$tr" --db "$mdb" init >/dev/null 2>&1 || fail "'transreg init' failed"
	v=1
	while [ "$v" -le "$NV" ]; do
		# shellcheck disable=SC2046
		"$tr" --db "$mdb" submit $(t=1; while [ "$t" -le "$NT" ]; do
		    printf '%s/tpl/%d/m%d.json ' "$tmp" "$t" "$v";
		    t=$((t + 1)); done) >/dev/null 2>"$tmp/err" ||
		    { tail -3 "$tmp/err" >&2; fail "submitting version $v failed"; }
		v=$((v + 1))
	done
	t=1
	while [ "$t" -le "$NT" ]; do
		slug=$(printf 'scale-%05d' "$t")
		for v in 1 2 3 4; do
			# An override only where QA failed.  No exports
			# made at publication: 40 000 of them are not what
			# this measures (search, pages, audit).
			"$tr" --db "$mdb" review approve "$slug@$v" \
			    --reason "bench" --no-exports >/dev/null \
			    2>"$tmp/err" ||
			"$tr" --db "$mdb" review approve "$slug@$v" \
			    --reason "bench" --override "bench data" \
			    --no-exports >/dev/null 2>"$tmp/err" ||
			    { cat "$tmp/err" >&2; fail "approve $slug@$v failed"; }
		done
		"$tr" --db "$mdb" review withdraw "$slug@1" --reason "bench" \
		    --superseded-by 2 >/dev/null 2>"$tmp/err" ||
		    { cat "$tmp/err" >&2; fail "withdraw $slug@1 failed"; }
		t=$((t + 1))
	done
	# The copies k = 1 .. n/NT - 1 of every template row: ids shifted
	# by k times the table's largest id, slugs numbered k * NT + t.
	sqlite3 "$mdb" <<-EOF >/dev/null || fail "copying the templates failed"
		PRAGMA journal_mode = WAL;
	BEGIN;
	CREATE TEMP TABLE k AS WITH RECURSIVE s(k) AS (SELECT 1
	    WHERE $n / $NT > 1 UNION ALL
	    SELECT k + 1 FROM s WHERE k < $n / $NT - 1) SELECT k FROM s;
	CREATE TEMP TABLE m AS SELECT
	    (SELECT max(id) FROM product) AS p,
	    (SELECT max(id) FROM product_version) AS v,
	    (SELECT max(id) FROM provenance) AS pr,
	    (SELECT max(id) FROM raw_file) AS rf,
	    (SELECT max(id) FROM measurement_set) AS ms,
	    (SELECT max(id) FROM incidence) AS i,
	    (SELECT max(id) FROM sphere_curve) AS sc,
	    (SELECT max(id) FROM qa_run) AS q,
	    (SELECT max(id) FROM qa_result) AS qr,
	    (SELECT max(id) FROM review_event) AS re;
	CREATE TEMP TABLE slugs AS SELECT p.id AS id, p.slug AS old,
	    k.k AS k, printf('scale-%05d',
	    k.k * $NT + CAST(substr(p.slug, 7) AS INTEGER)) AS new
	    FROM product p, k;
	INSERT INTO product (id, slug, manufacturer_id, created_at)
	SELECT p.id + s.k * m.p, s.new, p.manufacturer_id, p.created_at
	    FROM product p JOIN slugs s ON s.id = p.id, m;
	INSERT INTO product_version SELECT v.id + s.k * m.v,
	    v.product_id + s.k * m.p, v.version, 'submitted', v.name, v.type,
	    v.thickness_mm, v.description, v.note, v.diffuse_reflectance,
	    v.specular_reflectance, v.submitter, v.created_at,
	    v.content_sha256, replace(v.manifest_json, '"' || s.old || '"',
	    '"' || s.new || '"')
	    FROM product_version v JOIN slugs s ON s.id = v.product_id, m;
	CREATE TEMP TABLE vk AS SELECT v.id AS vid, s.k AS k, s.old AS old,
	    s.new AS new FROM product_version v JOIN slugs s
	    ON s.id = v.product_id;
	CREATE INDEX vk_vid ON vk(vid);
	INSERT INTO provenance SELECT x.id + vk.k * m.pr,
	    x.version_id + vk.k * m.v, x.lab, x.instrument, x.method,
	    x.operator, x.measured_on, x.sample_id, x.sample_size,
	    x.illuminated_diameter_mm, x.detector_solid_angle_sr,
	    x.relative_uncertainty, x.detection_limit, x.orientation, x.notes
	    FROM provenance x JOIN vk ON vk.vid = x.version_id, m;
	INSERT INTO raw_file SELECT x.id + vk.k * m.rf,
	    x.version_id + vk.k * m.v, x.seq, x.path,
	    CASE WHEN x.path = 'manifest.json' THEN length(CAST(replace(
		CAST(x.content AS TEXT), '"' || vk.old || '"',
		'"' || vk.new || '"') AS BLOB)) ELSE x.size END,
	    x.sha256,
	    CASE WHEN x.path = 'manifest.json' THEN CAST(replace(
		CAST(x.content AS TEXT), '"' || vk.old || '"',
		'"' || vk.new || '"') AS BLOB) ELSE x.content END
	    FROM raw_file x JOIN vk ON vk.vid = x.version_id, m;
	INSERT INTO measurement_set SELECT x.id + vk.k * m.ms,
	    x.version_id + vk.k * m.v, x.seq, x.kind, x.side, x.layout,
	    x.format, x.provenance_id + vk.k * m.pr
	    FROM measurement_set x JOIN vk ON vk.vid = x.version_id, m;
	INSERT INTO incidence SELECT x.id + vk.k * m.i,
	    x.set_id + vk.k * m.ms, x.seq, x.theta_in_deg, x.phi_in_deg,
	    x.n_samples, x.theta_deg, x.phi_deg, x.value, x.bounds,
	    x.raw_file_id + vk.k * m.rf
	    FROM incidence x JOIN measurement_set s ON s.id = x.set_id
	    JOIN vk ON vk.vid = s.version_id, m;
	INSERT INTO sphere_curve SELECT x.id + vk.k * m.sc,
	    x.version_id + vk.k * m.v, x.seq, x.quantity, x.side, x.format,
	    x.provenance_id + vk.k * m.pr, x.n_points, x.theta_deg, x.value,
	    x.uncertainty, x.raw_file_id + vk.k * m.rf
	    FROM sphere_curve x JOIN vk ON vk.vid = x.version_id, m;
	INSERT INTO qa_run SELECT x.id + vk.k * m.q,
	    x.version_id + vk.k * m.v, x.ruleset, x.profile, x.params_json,
	    x.derived_json, x.verdict, x.actor, x.created_at
	    FROM qa_run x JOIN vk ON vk.vid = x.version_id, m;
	INSERT INTO qa_result SELECT x.id + vk.k * m.qr,
	    x.run_id + vk.k * m.q, x.seq, x.check_name, x.rule_version,
	    x.verdict, x.reason, x.metrics_json
	    FROM qa_result x JOIN qa_run r ON r.id = x.run_id
	    JOIN vk ON vk.vid = r.version_id, m;
	INSERT INTO qa_derived SELECT x.run_id + vk.k * m.q, x.t0, x.tdd
	    FROM qa_derived x JOIN qa_run r ON r.id = x.run_id
	    JOIN vk ON vk.vid = r.version_id, m;
	-- The review events in two steps, each status change after its
	-- event, as the registry's triggers want: out of 'submitted',
	-- then out of 'published'.
	CREATE TEMP TABLE ev AS SELECT x.id + vk.k * m.re AS id,
	    x.version_id + vk.k * m.v AS version_id, x.from_status,
	    x.to_status, x.reason, x.override_reason,
	    x.qa_run_id + vk.k * m.q AS qa_run_id, x.qa_verdict,
	    x.superseded_by, x.actor, x.at
	    FROM review_event x JOIN vk ON vk.vid = x.version_id, m;
	INSERT INTO review_event SELECT * FROM ev
	    WHERE from_status = 'submitted' ORDER BY id;
	UPDATE product_version SET status = (SELECT to_status FROM ev
	    WHERE ev.version_id = product_version.id AND
	    from_status = 'submitted') WHERE id IN (SELECT version_id FROM ev
	    WHERE from_status = 'submitted');
	INSERT INTO review_event SELECT * FROM ev
	    WHERE from_status = 'published' ORDER BY id;
	UPDATE product_version SET status = (SELECT to_status FROM ev
	    WHERE ev.version_id = product_version.id AND
	    from_status = 'published') WHERE id IN (SELECT version_id FROM ev
	    WHERE from_status = 'published');
	COMMIT;
	PRAGMA foreign_key_check;
	PRAGMA wal_checkpoint(TRUNCATE);
	ANALYZE;
	EOF
	bad=$(sqlite3 "$mdb" 'PRAGMA foreign_key_check' | wc -l)
	[ "$bad" -eq 0 ] || fail "the copies break $bad foreign keys"
	got=$(sqlite3 "$mdb" 'SELECT count(*) FROM product')
	[ "$got" -eq "$n" ] || fail "made $got products, not $n"
	# The search table (schema 0012) is the registry's triggers' to
	# keep, and they fired for every copied row: one row per product in
	# each scope (every product has published and submitted versions).
	got=$(sqlite3 "$mdb" 'SELECT count(*) FROM search_entry e JOIN
	    search_source s ON s.scope = e.scope AND
	    s.product_id = e.product_id AND s.version_id = e.version_id AND
	    s.n_versions = e.n_versions AND s.qa_verdict IS e.qa_verdict AND
	    s.t0 IS e.t0 AND s.tdd IS e.tdd')
	[ "$got" -eq $((2 * n)) ] ||
	    fail "the search table holds $got rows as the registry, not $((2 * n))"
	# Its trigram index (schema 0014) too, kept by the triggers on
	# search_entry: one row per search_entry row with its text, and
	# FTS5's own check of the index against that text.
	got=$(sqlite3 "$mdb" 'SELECT count(*) FROM search_entry e JOIN
	    search_trgm t ON t.rowid = e.product_id * 2 + e.scope AND
	    t.search_text = e.search_text')
	all=$(sqlite3 "$mdb" 'SELECT count(*) FROM search_trgm')
	[ "$got" -eq $((2 * n)) ] && [ "$all" -eq $((2 * n)) ] ||
	    fail "the trigram index holds $all rows, $got as the search table, not $((2 * n))"
	sqlite3 "$mdb" "INSERT INTO search_trgm (search_trgm)
	    VALUES ('integrity-check')" ||
	    fail "the trigram index does not match its rows"
}

t=1
while [ "$t" -le "$NT" ]; do
	template "$t"
	t=$((t + 1))
done
db=$tmp/scale.db
t0=$(now)
mkreg "$db" "$NPROD"
gen_s=$(elapsed "$t0")
# SCALE_KEEP=FILE keeps a copy of the registry (to profile it).
[ -n "${SCALE_KEEP:-}" ] && cp "$db" "$SCALE_KEEP"
nver=$(sqlite3 "$db" 'SELECT count(*) FROM product_version')
bytes=$(wc -c <"$db" | awk '{ print $1 }')
echo "scale: $NPROD products, $nver versions, generated in $gen_s s" \
    "($NT x $NV submitted with QA, the rest copied in SQL)"
awk -v b="$bytes" -v p="$NPROD" -v v="$nver" 'BEGIN {
	printf "scale: database %.1f MB: %.1f kB per product, %.1f kB per " \
	    "version\n", b / 1e6, b / p / 1e3, b / v / 1e3
	printf "scale_db_bytes_per_product=%.0f\n", b / p }'

# ---- serving -------------------------------------------------------
"$tr" --db "$db" serve --listen 127.0.0.1:0 --threads "$THREADS" \
    --per-address 256 >"$tmp/serve.out" 2>"$tmp/serve.log" &
spid=$!
base=
i=0
while [ "$i" -lt 100 ]; do
	# (the file may not be there yet)
	base=$(sed -n 's|^listening on \(http://[^ ]*\)/$|\1|p' \
	    "$tmp/serve.out" 2>/dev/null || true)
	[ -n "$base" ] && break
	kill -0 "$spid" 2>/dev/null || break
	sleep 0.1
	i=$((i + 1))
done
[ -n "$base" ] || { tail -5 "$tmp/serve.log" >&2; fail "the server did not start"; }

# What the rows fetch answers as it should, first.
curl -sS -f -o "$tmp/list.json" "$base/api/v1/products?q=scale&limit=20" ||
    fail "search failed"
[ "$(jq -r .total "$tmp/list.json")" -ge "$NPROD" ] ||
    fail "the search does not find the $NPROD products"
last=$(printf 'scale-%05d' "$NPROD")
curl -sS -f -o "$tmp/p.json" "$base/api/v1/products/$last" ||
    fail "GET the product $last failed"
[ "$(jq -r '[.versions[].version] | join(",")' "$tmp/p.json")" = 1,2,3,4 ] ||
    fail "a reader should see versions 1-4 of $last"
curl -sS -f -o "$tmp/p.html" "$base/products/$last" ||
    fail "GET the page of $last failed"

cat >"$tmp/search.lua" <<-EOF
	local q = {
	    "/api/v1/products?q=scale",
	    "/api/v1/products?q=panel%2017&limit=20",
	    "/api/v1/products?manufacturer=scale-maker-3",
	    "/api/v1/products?type=fabric&limit=50",
	    "/api/v1/products?t0_min=0.2&t0_max=0.25",
	    "/api/v1/products?sort=-t_vis_front&limit=20",
	    "/api/v1/products?tdd_min=0.1&offset=5000",
	    "/api/v1/products?q=scale-0999",
	}
	local i = 0
	request = function()
		i = i % #q + 1
		return wrk.format("GET", q[i])
	end
EOF
rand_script() {	# rand_script FILE PREFIX SUFFIX
	cat >"$1" <<-EOF
	math.randomseed(17)
	request = function()
		return wrk.format("GET", string.format("$2scale-%05d$3",
		    math.random(1, $NPROD)))
	end
	EOF
}
rand_script "$tmp/product.lua" /api/v1/products/ ""
rand_script "$tmp/page.lua" /products/ ""

printf 'scale %-16s %5s %9s %9s %9s %9s %9s\n' route conns req/s p50 p90 \
    p99 goal
row() {	# row NAME SCRIPT [GOAL_MS]
	wrk -t2 -c"$CONNS" -d"${SECS}s" --timeout 30s --latency -s "$2" \
	    "$base" >"$tmp/wrk.out" 2>&1 ||
	    { cat "$tmp/wrk.out" >&2; fail "wrk failed on $1"; }
	awk -v name="$1" -v c="$CONNS" -v goal="${3:-}" '
	function ms(v) {
		if (v ~ /us$/) return v / 1000
		if (v ~ /ms$/) return v + 0
		if (v ~ /s$/) return v * 1000
		return v + 0
	}
	$1 == "50%" { p50 = ms($2) }
	$1 == "90%" { p90 = ms($2) }
	$1 == "99%" { p99 = ms($2) }
	/^ *Socket errors:/ { bad = bad " " $0 }
	/^ *Non-2xx or 3xx responses:/ { bad = bad " " $0 }
	/ requests in / { nreq = $1 }
	/^Requests\/sec:/ { rps = $2 }
	END {
		if (rps == "" || p99 == "") {
			print "unreadable wrk output" > "/dev/stderr"
			exit 1
		}
		if (goal == "")
			printf "scale %-16s %5d %9.1f %9.3f %9.3f %9.3f\n",
			    name, c, rps, p50, p90, p99
		else
			printf "scale %-16s %5d %9.1f %9.3f %9.3f %9.3f " \
			    "%6s ms %s\n", name, c, rps, p50, p90, p99,
			    "< " goal, p99 < goal ? "(met)" : "(missed)"
		printf "scale_p99_ms_%s=%.3f\n", name, p99
		if (nreq + 0 == 0)
			bad = " no request completed"
		if (bad != "") {
			print "errors:" bad > "/dev/stderr"
			exit 1
		}
	}' "$tmp/wrk.out" || fail "$1: errors (above)"
}
row search "$tmp/search.lua" 10
row product-json "$tmp/product.lua"
row product-page "$tmp/page.lua" 50
kill -0 "$spid" 2>/dev/null || fail "the server died during the bench"
kill "$spid"
wait "$spid" 2>/dev/null || true
spid=

# ---- audit -----------------------------------------------------------
# 'transreg audit' over every version, on a tenth of the products and
# on all of them: seconds per version should stay the same.
small=$((NPROD / 10))
sdb=$tmp/small.db
mkreg "$sdb" "$small"
for which in small full; do
	if [ "$which" = small ]; then d=$sdb; else d=$db; fi
	nv=$(sqlite3 "$d" 'SELECT count(*) FROM product_version')
	t0=$(now)
	"$tr" --db "$d" audit >/dev/null 2>"$tmp/audit.err"
	arc=$?
	s=$(elapsed "$t0")
	# 0: no failures; 1: some version fails QA (a finding, not an error).
	[ "$arc" -le 1 ] || { tail -3 "$tmp/audit.err" >&2; fail "audit failed"; }
	runs=$(sqlite3 "$d" "SELECT count(*) FROM qa_run")
	[ "$runs" -ge $((2 * nv)) ] ||
	    fail "audit stored $runs runs, fewer than 2 per version"
	eval "aud_$which=$s nv_$which=$nv"
	awk -v s="$s" -v n="$nv" -v w="$which" 'BEGIN {
		printf "scale: transreg audit, %d versions: %.2f s, %.3f ms " \
		    "per version\n", n, s, s / n * 1000 }'
done
# shellcheck disable=SC2154
awk -v a="$aud_small" -v b="$aud_full" -v na="$nv_small" -v nb="$nv_full" \
    'BEGIN {
	r = (b / nb) / (a / na)
	printf "scale: audit time per version, %d vs %d versions: %.2f " \
	    "(1 = linear)\n", nb, na, r
	printf "scale_audit_linearity=%.3f\n", r }'
