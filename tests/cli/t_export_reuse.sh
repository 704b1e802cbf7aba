# t_export_reuse.sh - what 'transreg export' takes instead of redoing:
# the bsdf-xml writer reads one QA verdict, taken from the version's
# stored QA run when it is this build's; the bundle, the JSON record and
# the scene share one memo of the other formats' outputs.  Each path
# must write the bytes of the path it replaces: a registry whose version
# has a stored run against one submitted with --no-check (no run, so the
# checks run), and each format written alone against what the bundle
# holds.  The version-created line is the only difference allowed (each
# registry's own clock).
. tests/cli/lib.sh

# These are the paths that make an export: with the export cache (which
# t_export_cache.sh tests) each format alone would be read back from
# what the bundle's pass kept, not made.
TRANSREG_EXPORT_CACHE=off
export TRANSREG_EXPORT_CACHE

strip() {	# FILE: the document without its creation time
	grep -v 'version-created:' "$1"
}

a=$(newdb a)
tr --db "$a" init
tr --db "$a" submit "$EX/manifest.json"
check "submit stores a QA run" [ "$(dbsql "$a" 'SELECT count(*) FROM qa_run')" = 1 ]
tr --db "$a" export lumen-sandwich-70 --format bsdf-xml --out "$T/a"
check "bsdf-xml from the stored verdicts" [ "$rc" -eq 0 ]

if is_pg "$a"; then
	skip "bsdf-xml without a stored run" "one PostgreSQL database per test"
	skip "the same document" "one PostgreSQL database per test"
else
	b=$(newdb b)
	tr --db "$b" init
	tr --db "$b" submit --no-check "$EX/manifest.json"
	check "submit --no-check stores none" [ "$(dbsql "$b" 'SELECT count(*) FROM qa_run')" = 0 ]
	tr --db "$b" export lumen-sandwich-70 --format bsdf-xml --out "$T/b"
	check "bsdf-xml without a stored run (the checks run)" [ "$rc" -eq 0 ]
	strip "$T/a/lumen-sandwich-70-v1.xml" >"$T/a.xml"
	strip "$T/b/lumen-sandwich-70-v1.xml" >"$T/b.xml"
	check "the same document either way" cmp -s "$T/a.xml" "$T/b.xml"
fi

# A run stored under another profile is the latest: then the verdicts are
# not taken from it, the checks run, and the document is the same.
cat >"$T/strict.json" <<'EOF'
{"profile": "strict", "parameters": {"max_hole_deg": 10}}
EOF
tr --db "$a" check lumen-sandwich-70 --profile "$T/strict.json"
check "a run under another profile is stored" [ "$(dbsql "$a" 'SELECT count(*) FROM qa_run')" = 2 ]
tr --db "$a" export lumen-sandwich-70 --format bsdf-xml --out "$T/c"
strip "$T/c/lumen-sandwich-70-v1.xml" >"$T/c.xml"
strip "$T/a/lumen-sandwich-70-v1.xml" >"$T/a.xml"
check "the same document after it" cmp -s "$T/a.xml" "$T/c.xml"

# The bundle holds every other format made once: each file in it is the
# file that format writes alone.
tr --db "$a" export lumen-sandwich-70 --format bundle --out "$T/bundle"
check "bundle" [ "$rc" -eq 0 ]
mkdir -p "$T/unpacked"
tar -xzf "$T/bundle/lumen-sandwich-70-v1.tar.gz" -C "$T/unpacked"
same=1 nfiles=0
for f in bsdf-xml trans-normal trans-diffuse transdata json scene; do
	tr --db "$a" export lumen-sandwich-70 --format "$f" --out "$T/alone-$f"
	[ "$rc" -eq 0 ] || same=0
	for p in "$T/alone-$f"/*; do
		nfiles=$((nfiles + 1))
		cmp -s "$p" "$T/unpacked/lumen-sandwich-70-v1/$(basename "$p")" ||
		    same=0
	done
done
check "every format alone writes what the bundle holds ($nfiles files)" [ "$same" = 1 -a "$nfiles" -ge 8 ]

finish
