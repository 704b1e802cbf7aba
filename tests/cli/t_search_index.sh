# t_search_index.sh - the search table (schema 0012, search_entry, kept by
# the registry's triggers) answers every search exactly as the query it
# replaced: the old statement is kept here as SQL (the count and the
# page, each finding every product's latest visible version, its latest
# QA run, derived values and BSDF summary with correlated subqueries,
# as db/search.c did before 0012) and run through sqlite3 or psql; its
# rows are compared with the API's answer for a set of searches (every
# filter, sort key in both directions, limits and offsets) as an
# anonymous reader, two manufacturers and a reviewer, on a registry with
# versions in every status (submitted, published, rejected, withdrawn,
# retracted), a version without a QA run (stored in SQL, behind
# transreg's back, as the triggers must catch any writer), a BSDF XML
# product (summary columns); after each change that moves what search
# shows (reviews, a new version, an audit's new QA runs); then after an
# upgrade from schema 11 (the 0012 objects dropped: the tables a schema
# 11 registry has, with the same rows) by 'transreg init', and after an
# upgrade from schema 13 (0014's trigram index and sort indexes dropped,
# a version stored at schema 13).  The text searches (texts of 3
# characters and more, answered from the trigram index of 0014, and
# shorter ones, by the scan; with %, _, a backslash, quotes, a newline,
# upper and lower case ASCII and non-ASCII letters, texts spanning the
# newline between slug, name and maker) are generated from a list below,
# with the old statement's LIKE written for each.  Last, the index is
# shown to matter: with its insert trigger dropped (SQLite), a new
# product is missing from the text searches that should find it (those
# not in slug order: a page in slug order is read between keys from
# the connection's copy of the search table, db/search.c).
. tests/cli/lib.sh
fx=$TR_TOP/../shared/fixtures/bsdf-xml
db=$(newdb)
spid=
trap 'if [ -n "$spid" ]; then kill "$spid" 2>/dev/null; wait "$spid"; fi;
    rm -rf "$T"' EXIT

tr --db "$db" init
tr --db "$db" token create --role reviewer --name rev
REV=$(cat "$T/out")
tr --db "$db" token create --role manufacturer --manufacturer lumen-panels \
    --name lumen-lab
LUM=$(cat "$T/out")
tr --db "$db" token create --role manufacturer --manufacturer umbra \
    --name umbra-lab
UMB=$(cat "$T/out")
check "tokens" [ -n "$REV" -a -n "$LUM" -a -n "$UMB" ]

# The products: the example (lumen-panels) in five versions, a darker
# copy by umbra, a fabric copy by lumen-panels, a BSDF XML product.
dark_product "$T/dark" "Dark Panel Éclat"
cp -R "$EX" "$T/fab"
jq '.product.slug = "weave-1" | .product.name = "Weave One" |
    .product.type = "fabric"' "$EX/manifest.json" >"$T/fab/manifest.json"
bsdf_product "$T/xml" "$fx/2011-SA1.XML" sa1 "SA1 Blind"
P=lumen-sandwich-70
tr --db "$db" submit "$EX/manifest.json" "$T/dark/manifest.json" \
    "$T/fab/manifest.json" "$T/xml/manifest.json"
check "four products submitted" [ "$rc" -eq 0 ]

"$TRANSREG_BIN" --db "$db" serve --listen 127.0.0.1:0 --threads 2 \
    >"$T/serve.out" 2>"$T/serve.err" &
spid=$!
wait_listen "$T/serve.out" "$spid"
A=$B
check "serve announces its port" [ -n "$A" ]
[ -n "$A" ] || finish

# The old statement.  ALL: 1 for reviewers, else 0; MFR: the
# manufacturer principal's slug as a SQL literal, or NULL.
old_from() {	# old_from ALL MFR WHERE
	vis="(x.status IN ('published', 'withdrawn') OR 1 = $1 OR m.slug = $2)"
	printf '%s\n' " FROM product p JOIN manufacturer m ON m.id = p.manufacturer_id
	    JOIN product_version v ON v.product_id = p.id AND v.version =
	    (SELECT max(x.version) FROM product_version x
		WHERE x.product_id = p.id AND $vis)
	    LEFT JOIN qa_run q ON q.id = (SELECT max(r.id) FROM qa_run r
		WHERE r.version_id = v.id)
	    LEFT JOIN qa_derived d ON d.run_id = q.id
	    LEFT JOIN bsdf_summary s ON s.version_id = v.id WHERE 1 = 1 $3"
}
# e6 X: X in millionths, as an integer (NULL stays NULL).
e6() { echo "CAST(round($1 * 1000000) AS INTEGER)"; }
old_page() {	# old_page ALL MFR WHERE ORDER LIMIT OFFSET
	yvis="(y.status IN ('published', 'withdrawn') OR 1 = $1 OR m.slug = $2)"
	printf '%s\n' "SELECT p.slug || '|' || m.slug || '|' || m.name || '|' ||
	    v.name || '|' || v.type || '|' || v.version || '|' || v.status ||
	    '|' || v.created_at || '|' || coalesce(q.verdict, '') || '|' ||
	    coalesce(CAST($(e6 d.t0) AS TEXT), '') || '|' ||
	    coalesce(CAST($(e6 d.tdd) AS TEXT), '') || '|' ||
	    coalesce(CAST($(e6 s.t_vis_front) AS TEXT), '') || '|' ||
	    coalesce(CAST($(e6 s.tdd_front) AS TEXT), '') || '|' ||
	    coalesce(CAST($(e6 s.r_sol_back) AS TEXT), '') || '|' ||
	    (SELECT count(*) FROM product_version y
		WHERE y.product_id = p.id AND $yvis)
	    $(old_from "$1" "$2" "$3") ORDER BY $4 LIMIT $5 OFFSET $6"
}
# The API's rows in the same shape.
api_rows() {
	jq -r '.products[] | def e6: if . == null then "" else
	    (. * 1000000 | round | tostring) end;
	    [.product, .manufacturer.slug, .manufacturer.name, .name, .type,
	    (.version | tostring), .status, .created_at, (.qa // ""),
	    (.t0 | e6), (.tdd | e6), (.summary.t_vis_front | e6),
	    (.summary.tdd_front | e6), (.summary.r_sol_back | e6),
	    (.versions | tostring)] | join("|")' "$T/body"
}

# The searches: API query # the old statement's WHERE part # ORDER BY.
cat >"$T/searches" <<'EOF'
## p.slug
limit=2## p.slug
limit=2&offset=1## p.slug
limit=1&offset=3## p.slug
offset=50## p.slug
q=sandwich#AND (lower(p.slug) LIKE '%sandwich%' ESCAPE '\' OR lower(v.name) LIKE '%sandwich%' ESCAPE '\' OR lower(m.name) LIKE '%sandwich%' ESCAPE '\')# p.slug
q=UMBRA#AND (lower(p.slug) LIKE '%umbra%' ESCAPE '\' OR lower(v.name) LIKE '%umbra%' ESCAPE '\' OR lower(m.name) LIKE '%umbra%' ESCAPE '\')# p.slug
q=a%25n#AND (lower(p.slug) LIKE '%a\%n%' ESCAPE '\' OR lower(v.name) LIKE '%a\%n%' ESCAPE '\' OR lower(m.name) LIKE '%a\%n%' ESCAPE '\')# p.slug
q=e_p#AND (lower(p.slug) LIKE '%e\_p%' ESCAPE '\' OR lower(v.name) LIKE '%e\_p%' ESCAPE '\' OR lower(m.name) LIKE '%e\_p%' ESCAPE '\')# p.slug
q=%C3%89CLAT#AND (lower(p.slug) LIKE '%Éclat%' ESCAPE '\' OR lower(v.name) LIKE '%Éclat%' ESCAPE '\' OR lower(m.name) LIKE '%Éclat%' ESCAPE '\')# p.slug
q=%C3%A9clat#AND (lower(p.slug) LIKE '%éclat%' ESCAPE '\' OR lower(v.name) LIKE '%éclat%' ESCAPE '\' OR lower(m.name) LIKE '%éclat%' ESCAPE '\')# p.slug
q=synthetic)%0Alumen#AND (lower(p.slug) LIKE '%synthetic)' || NL || 'lumen%' ESCAPE '\' OR lower(v.name) LIKE '%synthetic)' || NL || 'lumen%' ESCAPE '\' OR lower(m.name) LIKE '%synthetic)' || NL || 'lumen%' ESCAPE '\')# p.slug
q=70%0A#AND (lower(p.slug) LIKE '%70' || NL || '%' ESCAPE '\' OR lower(v.name) LIKE '%70' || NL || '%' ESCAPE '\' OR lower(m.name) LIKE '%70' || NL || '%' ESCAPE '\')# p.slug
q=)#AND (lower(p.slug) LIKE '%)%' ESCAPE '\' OR lower(v.name) LIKE '%)%' ESCAPE '\' OR lower(m.name) LIKE '%)%' ESCAPE '\')# p.slug
q=-&sort=-slug#AND (lower(p.slug) LIKE '%-%' ESCAPE '\' OR lower(v.name) LIKE '%-%' ESCAPE '\' OR lower(m.name) LIKE '%-%' ESCAPE '\')# p.slug DESC
manufacturer=lumen-panels#AND m.slug = 'lumen-panels'# p.slug
manufacturer=umbra#AND m.slug = 'umbra'# p.slug
manufacturer=nobody#AND m.slug = 'nobody'# p.slug
type=fabric#AND v.type = 'fabric'# p.slug
type=translucent-panel&sort=-name#AND v.type = 'translucent-panel'# lower(v.name) DESC, p.slug
t0_min=0.2#AND d.t0 >= 0.2# p.slug
t0_max=0.2#AND d.t0 <= 0.2# p.slug
t0_min=0.1&t0_max=0.3&sort=-t0#AND d.t0 >= 0.1 AND d.t0 <= 0.3# d.t0 IS NULL, d.t0 DESC, p.slug
tdd_min=0.05&tdd_max=0.5#AND d.tdd >= 0.05 AND d.tdd <= 0.5# p.slug
t_vis_front_min=0.01#AND s.t_vis_front >= 0.01# p.slug
t_sol_back_max=0.9&r_vis_front_min=0#AND s.r_vis_front >= 0 AND s.t_sol_back <= 0.9# p.slug
qa=pass#AND q.verdict = 'pass'# p.slug
qa=fail#AND q.verdict = 'fail'# p.slug
qa=warn#AND q.verdict = 'warn'# p.slug
qa=not-applicable#AND q.verdict = 'not-applicable'# p.slug
qa=none#AND q.id IS NULL# p.slug
sort=slug## p.slug
sort=-slug&limit=3&offset=1## p.slug DESC
sort=name## lower(v.name), p.slug
sort=manufacturer## m.slug, p.slug
sort=-manufacturer## m.slug DESC, p.slug
sort=type## v.type, p.slug
sort=-type## v.type DESC, p.slug
sort=t0## d.t0 IS NULL, d.t0, p.slug
sort=-t0&limit=2&offset=2## d.t0 IS NULL, d.t0 DESC, p.slug
sort=tdd## d.tdd IS NULL, d.tdd, p.slug
sort=-tdd## d.tdd IS NULL, d.tdd DESC, p.slug
sort=qa## q.verdict IS NULL, q.verdict, p.slug
sort=-qa## q.verdict IS NULL, q.verdict DESC, p.slug
sort=created## v.created_at, p.slug
sort=-created## v.created_at DESC, p.slug
sort=t_vis_front## s.t_vis_front IS NULL, s.t_vis_front ASC, p.slug
sort=-tdd_back## s.tdd_back IS NULL, s.tdd_back DESC, p.slug
q=panel&manufacturer=lumen-panels&sort=-created&limit=1#AND (lower(p.slug) LIKE '%panel%' ESCAPE '\' OR lower(v.name) LIKE '%panel%' ESCAPE '\' OR lower(m.name) LIKE '%panel%' ESCAPE '\') AND m.slug = 'lumen-panels'# v.created_at DESC, p.slug
EOF

# Every sort key both ways, with an offset.
for k in "slug#p.slug" "name#lower(v.name)" "manufacturer#m.slug" \
    "type#v.type" "t0#d.t0" "tdd#d.tdd" "qa#q.verdict" \
    "created#v.created_at" t_vis_front t_vis_back r_vis_front r_vis_back \
    tdd_front tdd_back rdd_front rdd_back tdir_front tdir_back t_sol_front \
    t_sol_back r_sol_front r_sol_back; do
	key=${k%%#*}
	case $k in
	*#*) col=${k#*#} ;;
	*) col=s.$k ;;
	esac
	for dir in "" -; do
		if [ -z "$dir" ]; then d=""; else d=" DESC"; fi
		case $key in
		slug) ord="p.slug$d" ;;
		name|manufacturer|type|created) ord="$col$d, p.slug" ;;
		*) ord="$col IS NULL, $col$d, p.slug" ;;
		esac
		if [ -z "$dir" ]; then
			echo "sort=$key&limit=2&offset=1##$ord"
		else
			echo "sort=-$key&offset=3##$ord"
		fi
	done
done >>"$T/searches"

# The texts (JSON strings), each searched as the API's q and, in the
# old statement, as LIKE '%text%' over slug, name and maker in lower
# case (ASCII letters), with \, % and _ escaped by \; "TEXT|EXTRA|ORDER"
# adds EXTRA to the query and sorts by ORDER.
cat >"$T/texts" <<'TEXTS'
"sandwich"
"SANDWICH"
"Lumen"
"umb"
"UMB"
"mb"
"a"
"70"
"éc"
"Éclat"
"ÉCLAT"
"éclat"
"dark panel éclat"
"DARK PANEL ÉCLAT"
"lumen-sandwich-70"
"sandwich 70 (synthetic)"
"zzz"
"panel"
"panel|&limit=1&offset=1|p.slug"
"panel|&sort=-t0&limit=2&offset=1|d.t0 IS NULL, d.t0 DESC, p.slug"
"a|&sort=name&limit=2&offset=2|lower(v.name), p.slug"
"an%"
"%an"
"%%%"
"a%n"
"_an"
"e_p"
"___"
"w_ave"
"wea_e"
"a\\b"
"\\\\"
"o\"n"
"o'n"
"-70\nlumen"
"-70\nLUMEN S"
"70\n"
"\nlumen"
"synthetic)\nlumen panels"
"\nl"
"\n"
"ag"
"s ag"
"sa1"
"SA1 bl"
"late name"
"weave two"
"ave tw"
"wo"
"\"zq\""
"ZQ"
"5%_\\"
"%_\\x"
"aab"
"AAAB"
"aaaab"
"aaba"
"aab-m"
"ngstr"
"M XAAAB"
"aabÉ"
"Éaab"
"b É"
"old co"
"OLD CO"
"o"
"er\nÅng"
TEXTS
# shellcheck disable=SC2016
jq -r 'split("|") as $a | $a[0] as $t | "'"'"'" as $q |
    ($t | ascii_downcase | gsub("(?<c>[\\\\%_])"; "\\\(.c)") |
	gsub($q; $q + $q) | gsub("\n"; $q + " || NL || " + $q)) as $l |
    "\($q)%\($l)%\($q) ESCAPE \($q)\\\($q)" as $like |
    "q=\($t | @uri | gsub($q; "%27"))\($a[1] // "")#AND (lower(p.slug) LIKE \($like) OR lower(v.name) LIKE \($like) OR lower(m.name) LIKE \($like))# \($a[2] // "p.slug")"' \
    "$T/texts" >>"$T/searches"
# Each search without a limit again with limit=1, so that its page is
# full (or past the end) and its count is made; and, in slug order,
# with offset=1 too (the page is then read from its first row's slug,
# which the copy of the search table finds: db/search.c).
awk -F'#' -v OFS='#' '$1 !~ /limit=/ {
	q = $1 == "" ? "limit=1" : $1 "&limit=1"
	$1 = q; print
	if (q !~ /sort=|offset=/) { $1 = q "&offset=1"; print } }' \
    "$T/searches" >"$T/searches1"
cat "$T/searches1" >>"$T/searches"
check "the text searches are written ($(wc -l <"$T/texts") texts)" \
    [ "$(grep -c '^q=' "$T/searches")" -ge "$(wc -l <"$T/texts")" ]

# The API's default page size (db/db.h), for the old statement's LIMIT.
deflim=$(sed -n 's/^#define TR_SEARCH_LIMIT_DEFAULT[^0-9]*\([0-9]*\).*/\1/p' \
    "$TR_TOP/db/db.h")
cut -d'#' -f1 "$T/searches" >"$T/qs"

# compare STAGE: every search as every reader, the API's answers (one
# curl per reader) against the old statement's (one SQL script), each
# answer a line "== READER ?QUERY", its rows, "total|N|LIMIT|OFFSET".
compare() {
	stage=$1
	: >"$T/old.sql"
	: >"$T/new"
	for who in anon:0:NULL lumen:0:"'lumen-panels'" umbra:0:"'umbra'" \
	    rev:1:NULL; do
		name=${who%%:*}
		rest=${who#*:}
		all=${rest%%:*}
		mfr=${rest#*:}
		while IFS='#' read -r qs where order; do
			lim=$(printf "%s\n" "$qs" | sed -n 's/.*limit=\([0-9]*\).*/\1/p')
			off=$(printf "%s\n" "$qs" | sed -n 's/.*offset=\([0-9]*\).*/\1/p')
			lim=${lim:-$deflim}
			off=${off:-0}
			printf '%s\n' "SELECT '== $name ?$qs';" >>"$T/old.sql"
			printf '%s\n' "$(old_page "$all" "$mfr" "$where" "$order" \
			    "$lim" "$off");" >>"$T/old.sql"
			printf '%s\n' "SELECT 'total|' || count(*) || '|$lim|$off'
			    $(old_from "$all" "$mfr" "$where");" >>"$T/old.sql"
		done <"$T/searches"
		case $name in
		anon) set -- ;;
		lumen) set -- -H "Authorization: Bearer $LUM" ;;
		umbra) set -- -H "Authorization: Bearer $UMB" ;;
		rev) set -- -H "Authorization: Bearer $REV" ;;
		esac
		# shellcheck disable=SC2046
		curl -s "$@" $(sed "s|^|$A/api/v1/products?|" "$T/qs") |
		    jq -n -r --rawfile qs "$T/qs" --arg who "$name" '
		    def e6: if . == null then "" else
			(. * 1000000 | round | tostring) end;
		    ($qs | rtrimstr("\n") | split("\n")) as $q |
		    [inputs] | to_entries[] | "== \($who) ?\($q[.key])",
		    (.value.products[] | [.product, .manufacturer.slug,
			.manufacturer.name, .name, .type, (.version | tostring),
			.status, .created_at, (.qa // ""), (.t0 | e6),
			(.tdd | e6), (.summary.t_vis_front | e6),
			(.summary.tdd_front | e6), (.summary.r_sol_back | e6),
			(.versions | tostring)] | join("|")),
		    "total|\(.value.total)|\(.value.limit)|\(.value.offset)"' \
		    >>"$T/new" || echo "# $stage: an API answer is not a product list"
	done
	# NL: a newline in the engine's SQL.
	if is_pg "$db"; then
		sed 's/ NL / chr(10) /g' "$T/old.sql" |
		    psql -X -q -tA -v ON_ERROR_STOP=1 -d "$db"
	else
		sed 's/ NL / char(10) /g' "$T/old.sql" | sqlite3 "$db"
	fi >"$T/old" 2>"$T/old.err" || sed 's/^/# /' "$T/old.err"
	nq=$(grep -c '^== ' "$T/new")
	if ! cmp -s "$T/old" "$T/new" && [ "${expect_differ:-0}" != 1 ]; then
		diff "$T/old" "$T/new" | head -40 | sed 's/^/# /'
	fi
	same=no
	[ -s "$T/old" ] && cmp -s "$T/old" "$T/new" &&
	    [ "$nq" -eq $((4 * $(wc -l <"$T/searches"))) ] && same=yes
	if [ "${expect_differ:-0}" = 1 ]; then
		# The answers must differ, and only where the unkept index
		# is read: in the text searches.
		check "$stage: the answers differ from the old query's" \
		    sh -c "[ $same = no ] && [ -s '$T/old' ] &&
		    [ $nq -eq $((4 * $(wc -l <"$T/searches"))) ]"
		return
	fi
	check "$stage: $nq searches (every filter and sort, 4 readers) as the old query" \
	    [ "$same" = yes ]
	cp "$T/old" "$T/all-$stage"
}

# act ARGS...: transreg ARGS, counted in $acts_bad when it fails.
acts_bad=0
act() {
	tr "$@"
	[ "$rc" -eq 0 ] && return 0
	echo "# failed: transreg $*"
	sed 's/^/#   /' "$T/err"
	acts_bad=$((acts_bad + 1))
}
# approve SPEC: with an override only where QA failed.
approve() {
	tr --db "$db" review approve "$1" --reason ok
	[ "$rc" -eq 0 ] || act --db "$db" review approve "$1" --reason ok \
	    --override "test data"
}
# total WHO-TOKEN QUERY: the API's total.
total() {
	if [ -n "$1" ]; then
		curl -s -H "Authorization: Bearer $1" "$A/api/v1/products?$2"
	else
		curl -s "$A/api/v1/products?$2"
	fi | jq -r .total
}

# A product stored in SQL, behind transreg's back: no QA run.  And one
# for the count's matcher (db/search.c: ASCII texts are counted from a
# copy of the search table): a slug of repeated partial prefixes
# ('aab' in 'aaab'), a name with letters beyond ASCII before and after
# ASCII ones, upper and lower case.
sql_version "$db"
sql_product "$db" aaab-matcher 'Ångström XaAAb ÉaabÉ' fabric
compare submitted
check "submitted: the reviewer sees six products, umbra one, a reader none" \
    [ "$(total "$REV" "")" = 6 -a "$(total "$UMB" "")" = 1 -a \
    "$(total "" "")" = 0 ]

# Reviews: every status.
approve "$P@1"
act --db "$db" submit "$EX/manifest.json"
approve "$P@2"
act --db "$db" review withdraw "$P@1" --reason "old" --superseded-by 2
act --db "$db" submit "$EX/manifest.json"
act --db "$db" submit "$EX/manifest.json"
act --db "$db" review reject "$P@4" --reason "no"
act --db "$db" submit "$EX/manifest.json"
act --db "$db" --token "$LUM" review retract "$P@5" --reason "taken back"
approve weave-1@1
act --db "$db" submit "$T/fab/manifest.json"
act --db "$db" review reject weave-1@2 --reason "no"
approve sa1@1
check "the reviews and submissions succeed" [ "$acts_bad" -eq 0 ]
check "every status is in the registry" [ "$(dbsql "$db" "SELECT
    count(DISTINCT status) FROM product_version")" -eq 5 ]
compare reviewed
# The newline case is a real one: over the three joined, it would match.
if is_pg "$db"; then nl="chr(10)"; else nl="char(10)"; fi
check "a text with a newline is matched field by field (joined it would match)" \
    [ "$(dbsql "$db" "SELECT count(*) FROM search_entry WHERE
    lower(search_text) LIKE '%synthetic)' || $nl || 'lumen%'")" -gt 0 -a \
    "$(total "$REV" "q=synthetic)%0Alumen")" = 0 ]
check "the texts of the searches match something (ÉCLAT, ')', '-')" \
    [ "$(total "$REV" "q=%C3%89CLAT")" -ge 1 -a \
    "$(total "" "q=)")" -ge 1 -a "$(total "" "q=-")" -ge 2 ]
check "a reader sees version 2 of $P, the reviewer version 5 (retracted)" \
    sh -c "grep -q '^$P|.*|2|published|' '$T/all-reviewed' &&
    grep -q '^$P|.*|5|retracted|' '$T/all-reviewed'"

# An audit stores a new QA run for every version; a version published in
# SQL (its event first, as the registry's triggers want).
tr --db "$db" audit
check "audit runs (0: no failures, 1: findings)" [ "$rc" -le 1 ]
dbsql "$db" "INSERT INTO review_event (version_id, from_status, to_status,
    reason, actor, at) SELECT v.id, 'submitted', 'published', 'sql', 'sql',
    '2026-01-02T00:00:00Z' FROM product_version v JOIN product p ON
    p.id = v.product_id WHERE p.slug = 'old-panel'"
dbsql "$db" "UPDATE product_version SET status = 'published' WHERE
    product_id = (SELECT id FROM product WHERE slug = 'old-panel')"
check "old-panel published in SQL" [ "$(dbsql "$db" "SELECT status FROM
    product_version v JOIN product p ON p.id = v.product_id WHERE
    p.slug = 'old-panel'")" = published ]
compare audited

# The upgrade: without the objects of 0012 and later this is a schema 11
# registry (0012 adds them and touches no other table; so does 0013, the
# export cache, and 0014, search_entry's trigram index and sort indexes,
# which go with the table on PostgreSQL).
if is_pg "$db"; then
	dbsql "$db" "SET client_min_messages = warning;
	    DROP VIEW search_source; DROP TABLE search_entry;
	    DROP FUNCTION tr_search_version() CASCADE;
	    DROP FUNCTION tr_search_of_version() CASCADE;
	    DROP FUNCTION tr_search_of_run() CASCADE;
	    DROP FUNCTION tr_search_refresh(BIGINT);
	    DROP TABLE export_cache;
	    DELETE FROM schema_migration WHERE version >= 12"
else
	dbsql "$db" "DROP TRIGGER search_version_insert;
	    DROP TRIGGER search_version_status; DROP TRIGGER search_qa_run;
	    DROP TRIGGER search_qa_derived; DROP TRIGGER search_bsdf_summary;
	    DROP VIEW search_source; DROP TABLE search_entry;
	    DROP TABLE search_trgm;
	    DROP TABLE export_cache;
	    DELETE FROM schema_migration WHERE version >= 12"
fi
tr --db "$db" list
check "a schema 11 registry is refused until upgraded" sh -c \
    "[ $rc -ne 0 ] && grep -q 'schema 11 is older than $(latest_schema)' '$T/err'"
# Something the search shows changes while at schema 11.
dbsql "$db" "INSERT INTO review_event (version_id, from_status, to_status,
    reason, actor, at) SELECT v.id, 'published', 'withdrawn', 'sql', 'sql',
    '2026-01-03T00:00:00Z' FROM product_version v JOIN product p ON
    p.id = v.product_id WHERE p.slug = 'weave-1' AND v.version = 1"
dbsql "$db" "UPDATE product_version SET status = 'withdrawn' WHERE
    version = 1 AND product_id = (SELECT id FROM product
    WHERE slug = 'weave-1')"
tr --db "$db" init
check "transreg init upgrades a schema 11 registry" \
    grep -q "schema $(latest_schema) ($(migrations_after 11) migrations\\? applied)" "$T/out"
compare upgraded
check "upgraded: weave-1@1 withdrawn at schema 11 is listed as such" \
    grep -q '^weave-1|.*|1|withdrawn|' "$T/all-upgraded"
# And kept up to date after the upgrade.
approve dark-panel@1
act --db "$db" submit "$T/dark/manifest.json"
check "after the upgrade: the review and the submission succeed" \
    [ "$acts_bad" -eq 0 ]
compare after-upgrade

# The upgrade from schema 13: without 0014's objects (the trigram index,
# its triggers and the sort indexes), with a version stored in SQL at
# schema 13 (a new name for the search table's triggers of 0012 to
# show), then 'transreg init'.
if is_pg "$db"; then
	dbsql "$db" "DROP INDEX search_entry_trgm;
	    $(sed -n 's/^CREATE INDEX \(search_entry_by_[a-z0-9_]*\) .*/DROP INDEX \1;/p' \
	    "$TR_TOP/schema/pg/0014_search_trigram.sql")
	    DELETE FROM schema_migration WHERE version >= 14"
else
	dbsql "$db" "DROP TRIGGER search_trgm_insert;
	    DROP TRIGGER search_trgm_delete; DROP TRIGGER search_trgm_update;
	    DROP TABLE search_trgm;
	    $(sed -n 's/^CREATE INDEX \(search_entry_by_[a-z0-9_]*\) .*/DROP INDEX \1;/p' \
	    "$TR_TOP/schema/0014_search_trigram.sql")
	    DELETE FROM schema_migration WHERE version >= 14"
fi
check "schema 13: no sort index left" [ "$(dbsql "$db" "$(if is_pg "$db"; then
    echo "SELECT count(*) FROM pg_indexes WHERE indexname LIKE 'search_entry_by%'"
    else echo "SELECT count(*) FROM sqlite_schema WHERE name LIKE 'search_entry_by%'
    OR name LIKE 'search_trgm%'"; fi)")" -eq 0 ]
dbsql "$db" "INSERT INTO product_version (product_id, version, name, type,
    submitter, created_at, content_sha256, manifest_json) SELECT id, 2,
    'Late Name \"Zq\" 5%_\\x', 'translucent-panel', 'cli:old',
    '2026-01-04T00:00:00Z', 'h', '{}' FROM product WHERE slug = 'old-panel'"
tr --db "$db" init
check "transreg init upgrades a schema 13 registry" \
    grep -q "schema $(latest_schema) ($(migrations_after 13) migrations\\? applied)" "$T/out"
compare upgraded-13
check "upgraded from 13: the version stored at 13 is found by its name" \
    [ "$(total "$REV" "q=late%20name")" = 1 -a \
    "$(total "$REV" "q=%22zq%22%205%25_%5C")" = 1 ]
act --db "$db" review reject old-panel@2 --reason "no"
check "after the upgrade from 13: the review succeeds" [ "$acts_bad" -eq 0 ]
compare after-upgrade-13

# The trigram index matters: with its insert trigger dropped, a new
# product ('Weave Two') is in search_entry but not in search_trgm, and
# the text searches that should find it do not (on SQLite; PostgreSQL
# keeps its GIN index itself).
if is_pg "$db"; then
	skip "a search_trgm not kept gives other answers" \
	    "PostgreSQL keeps its indexes itself"
else
	dbsql "$db" "DROP TRIGGER search_trgm_insert"
	jq '.product.slug = "weave-2" | .product.name = "Weave Two" |
	    .product.type = "fabric"' "$EX/manifest.json" \
	    >"$T/fab/manifest.json"
	act --db "$db" submit "$T/fab/manifest.json"
	expect_differ=1 compare unkept
	# A page in slug order is read between keys that the copy of the
	# search table finds (db/search.c), so it does not ask the index.
	check "unkept: the reviewer's 'weave two' by name finds nothing, in slug order (the copy) and the scan (2 characters) find it" \
	    [ "$(total "$REV" "q=weave%20two&sort=name")" = 0 -a \
	    "$(total "$REV" "q=weave%20two")" = 1 -a \
	    "$(total "$REV" "q=wo")" -ge 1 -a \
	    "$(dbsql "$db" "SELECT count(*) FROM search_entry WHERE
	    search_text LIKE '%weave two%'")" -ge 1 ]
fi

finish
