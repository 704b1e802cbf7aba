# t_export.sh - the export framework, the JSON record and the bundle:
# reproducible bytes, recorded hashes, export --verify.
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"

tr --db "$db" export --list
check "export --list names json and bundle" grep -q '^json ' "$T/out"
tr --db "$db" export lumen-sandwich-70 --format nosuch --out "$T/x"
check "unknown format is a usage error" [ "$rc" -eq 2 ]
check "and nothing is created" [ ! -e "$T/x" ]
touch "$T/afile"
tr --db "$db" export lumen-sandwich-70 --format json --out "$T/afile"
check "--out on a regular file fails" [ "$rc" -eq 1 ]
check "naming it" grep -q "afile: exists and is not a directory" "$T/err"

tr --db "$db" export lumen-sandwich-70 --format json --out "$T/a"
check "export json" [ "$rc" -eq 0 -a -f "$T/a/lumen-sandwich-70-v1.json" ]
J=$T/a/lumen-sandwich-70-v1.json
check "record format" [ "$(jq -r .format "$J")" = transreg-record/1 ]
check "record names the version" [ "$(jq -r '.product.slug + "@" + (.version|tostring)' "$J")" = lumen-sandwich-70@1 ]
check "record carries T_dd" [ "$(jq -r '.derived.t_dd.source' "$J")" = sphere ]
check "record carries the QA rule versions" [ "$(jq '[.qa.checks[].rule_version] | length' "$J")" = 9 ]
check "record carries provenance" [ "$(jq -r '.measurements[0].provenance.lab' "$J")" = "Synthetic Goniophotometry Lab" ]
check "record carries the content hash" [ "$(jq -r .content_sha256 "$J")" = "$(dbsql "$db" 'SELECT content_sha256 FROM product_version')" ]

# Every other export it lists has exactly the hash of the file written.
ok_all=1
for f in $(jq -r '.exports[].format' "$J" | sort -u); do
	tr --db "$db" export lumen-sandwich-70 --format "$f" --out "$T/o-$f"
	for name in $(jq -r --arg f "$f" '.exports[] | select(.format==$f) | .file' "$J"); do
		want=$(jq -r --arg n "$name" '.exports[] | select(.file==$n) | .sha256' "$J")
		got=$(sha256sum "$T/o-$f/$name" | cut -d' ' -f1)
		[ "$want" = "$got" ] || ok_all=0
	done
done
check "record hashes equal the exported files" [ "$ok_all" = 1 ]
nexp=$(jq '.exports | length' "$J")
check "record lists the other exports ($nexp files)" [ "$nexp" -ge 6 ]
check "record states the Radiance fidelity" [ "$(jq -r '.radiance_fidelity["trans-normal"].angles | length' "$J")" = 16 ]

tr --db "$db" export lumen-sandwich-70 --format json --format bundle --out "$T/b"
check "two formats in one call" [ "$rc" -eq 0 ]
tr --db "$db" export --list
awk '{ print $1 }' "$T/out" | sort >"$T/all.want"
tr --db "$db" export lumen-sandwich-70 --format all --out "$T/all"
check "--format all writes them all" [ "$rc" -eq 0 ]
cut -f1 "$T/out" | sort -u >"$T/all.got"
check "one or more files of every format of --list" cmp -s "$T/all.want" \
    "$T/all.got"
check "the same json as --format json" cmp -s "$J" \
    "$T/all/lumen-sandwich-70-v1.json"
check "json is byte-identical when exported again" cmp -s "$J" "$T/b/lumen-sandwich-70-v1.json"
B=$T/b/lumen-sandwich-70-v1.tar.gz
tr --db "$db" export lumen-sandwich-70 --format bundle --out "$T/c"
check "bundle is byte-identical when exported again" cmp -s "$B" "$T/c/lumen-sandwich-70-v1.tar.gz"
mkdir "$T/unpack"
tar xzf "$B" -C "$T/unpack"
check "bundle holds the raw files" cmp -s "$T/unpack/lumen-sandwich-70-v1/raw/sphere.csv" "$EX/sphere.csv"
check "bundle holds the QA report" [ -f "$T/unpack/lumen-sandwich-70-v1/report/qa.md" -a -f "$T/unpack/lumen-sandwich-70-v1/report/index.html" -a -f "$T/unpack/lumen-sandwich-70-v1/report/transmittance.svg" ]
check "the bundled report is the report command's" sh -c "'$TRANSREG_BIN' --db '$db' report lumen-sandwich-70@1 --out '$T/rep' >/dev/null && cmp -s '$T/rep/qa.md' '$T/unpack/lumen-sandwich-70-v1/report/qa.md'"
check "bundle holds the json record" [ -f "$T/unpack/lumen-sandwich-70-v1/lumen-sandwich-70-v1.json" ]
check "SHA256SUMS verifies" sh -c "cd '$T/unpack/lumen-sandwich-70-v1' && sha256sum -c --quiet SHA256SUMS"
nsum=$(wc -l <"$T/unpack/lumen-sandwich-70-v1/SHA256SUMS")
nfile=$(find "$T/unpack" -type f ! -name SHA256SUMS | wc -l)
check "SHA256SUMS lists every file ($nsum)" [ "$nsum" = "$nfile" ]

# The bundle lists its parts; the optional one is the report's maps,
# which need the image plugin.  A program without it (a copy with no
# image plugin beside it) makes a bundle without them, and verify tells
# the two apart.
P1=$T/unpack/lumen-sandwich-70-v1/bundle.json
check "bundle.json lists the exports it holds: the JSON record and the formats of its exports" [ "$(jq -r '.exports | sort | join(" ")' "$P1")" = "$(jq -r '[.exports[].format] + ["json"] | unique | join(" ")' "$T/unpack/lumen-sandwich-70-v1/lumen-sandwich-70-v1.json")" ]
check "bundle.json: the report's 15 maps included" [ "$(jq -r '"\(.report.maps) \(.report.png_maps) \(.report.exr_maps)"' "$P1")" = "included 15 15" ]
check "as many maps as the bundle holds" [ "$(ls "$T/unpack/lumen-sandwich-70-v1/report" | grep -c '^btdf-.*\.png$')" = 15 ]
check "bundle.json: the raw files, as many as the manifest names plus itself" [ "$(jq -r .raw_files "$P1")" = "$(find "$T/unpack/lumen-sandwich-70-v1/raw" -type f | wc -l)" ]
tr --db "$db" export --verify "$B"
check "verify names a bundle's parts" grep -q "^$B: holds [0-9]* exports, the QA report with its 15 PNG and EXR maps and 18 raw files\$" "$T/out"
inst=$(strings "$TRANSREG_BIN" | grep '/transreg-image\.so$' | head -n 1)
if [ -n "$inst" ] && [ -e "$inst" ]; then
	skip "a bundle made without the image plugin" "one is installed at $inst"
else
	bare_program "$T/noplug" "$db"
	"$T/noplug/transreg" --db "$db" export lumen-sandwich-70 --format bundle --out "$T/np" >/dev/null 2>&1
	check "a program without the plugin makes a bundle" [ -s "$T/np/lumen-sandwich-70-v1.tar.gz" ]
	check "which differs" sh -c "! cmp -s '$B' '$T/np/lumen-sandwich-70-v1.tar.gz'"
	tar -xzOf "$T/np/lumen-sandwich-70-v1.tar.gz" lumen-sandwich-70-v1/bundle.json >"$T/np.json"
	check "its bundle.json says the maps are missing, and why" [ "$(jq -r '"\(.report.maps) \(.report.png_maps)"' "$T/np.json")" = "missing 0" -a "$(jq -r '.report.maps_missing_because' "$T/np.json" | grep -c 'image support')" = 1 ]
	tr --db "$db" export --verify "$T/np/lumen-sandwich-70-v1.tar.gz"
	check "verify: also current" grep -q 'current$' "$T/out"
	check "but WITHOUT its maps, said so" grep -q 'the QA report WITHOUT its PNG and EXR maps (made without image support' "$T/out"
fi

tr --db "$db" export --verify "$J"
check "verify: unmodified and current" grep -q 'current' "$T/out"
cp "$J" "$T/changed.json"
printf ' ' >>"$T/changed.json"
tr --db "$db" export --verify "$T/changed.json"
check "verify: a changed byte is not recognised" [ "$rc" -eq 1 ]
check "and said so" grep -q 'not a recorded export' "$T/err"
tr --db "$db" submit "$EX/manifest.json"
tr --db "$db" export --verify "$B"
check "verify: superseded after version 2" grep -q 'superseded by lumen-sandwich-70@2' "$T/out"
check "superseded exits 1" [ "$rc" -eq 1 ]
tr --db "$db" log
check "exports are in the audit log" grep -q '	export	lumen-sandwich-70@1' "$T/out"
dbsql "$db" "DELETE FROM export_file" 2>"$T/sqlerr"
check "export records are append-only" grep -q 'append-only' "$T/sqlerr"
# The format list needs no registry.
(cd "$T" && "$TRANSREG_BIN" --db "$T/none.db" export --list) >"$T/out" 2>"$T/err"
check "export --list works without a registry" grep -q '^bsdf-xml ' "$T/out"
check "export --list creates no registry" [ ! -e "$T/none.db" ]
finish
