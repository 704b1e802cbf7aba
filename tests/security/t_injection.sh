# t_injection.sh - issue 12, finding 1: no registry text becomes a command
# or a new line in an exported file.  Ingest refuses line breaks and
# control characters in one-line manifest strings (also tests/bad/78..83);
# a registry that already holds such names (an older one: planted here
# behind transreg's back) still exports files in which every name stays
# on its one comment line.  Every format is exported; the scene's run
# script is run with stub Radiance programs on PATH whose oconv and xform
# run '!' lines as Radiance does, and nothing of the payload may run.
. tests/cli/lib.sh
db=$(newdb)
tr --db "$db" init
tr --db "$db" submit "$EX/manifest.json"
check "the example is submitted" [ "$rc" -eq 0 ]

# --- ingest: one-line fields refuse what would break a line --------------
cp -R "$EX" "$T/ex"
before=$(dbsum "$db")
i=0
refused=0
for payload in 'X\n!touch PWNED' 'X\rtouch PWNED' 'X\u001b]0;t\u0007' \
    'X\u0085touch PWNED' 'X\u2028touch PWNED' 'X\u2029touch PWNED' \
    'X\u007f' 'X\ttouch PWNED'; do
	for field in .product.name .manufacturer.name \
	    '.measurements[0].provenance.lab' .note; do
		i=$((i + 1))
		jq "$field = \"$payload\"" "$EX/manifest.json" \
		    >"$T/ex/m$i.json"
		tr --db "$db" submit "$T/ex/m$i.json"
		if [ "$rc" -ne 1 ] || ! grep -q "m$i.json: .*contains" "$T/err"
		then
			echo "# not refused: $field = $payload (rc $rc)"
			sed 's/^/#   /' "$T/err"
		else
			refused=$((refused + 1))
		fi
	done
done
check "$i hostile one-line strings refused, each naming file and field" \
    [ "$refused" -eq "$i" ]
check "the registry is unchanged after them" [ "$(dbsum "$db")" = "$before" ]
jq '.product.name = "X\ntouch PWNED"' "$EX/manifest.json" >"$T/ex/n.json"
tr --db "$db" submit "$T/ex/n.json"
check "the error names manifest, field and the character" \
    grep -q "n.json: product.name: 'name' contains a newline at byte 2" \
    "$T/err"
jq '.product.description = "two lines,\n\ttabbed"' "$EX/manifest.json" \
    >"$T/ex/d.json"
tr --db "$db" submit "$T/ex/d.json"
check "a multi-line field (product.description) may hold a newline" \
    [ "$rc" -eq 0 ]

# --- an older registry that holds hostile names -------------------------
nl=$(printf '\nx'); nl=${nl%x}
hname="X$nl!touch PWNED-rad$nl""touch PWNED-sh$nl""echo \"\$(touch PWNED-q)\""
maker="Evil$(printf '\r')!touch PWNED-cr$(printf '\342\200\250')touch PWNED-ls"
sq() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/''/g")"; }
# product_version is immutable (a trigger): lift it for the one update.
set_name="UPDATE product_version SET name = $(sq "$hname"),
    description = $(sq "d$nl!touch PWNED-desc")"
if is_pg "$db"; then
	dbsql "$db" "ALTER TABLE product_version DISABLE TRIGGER
	    product_version_immutable; $set_name; ALTER TABLE product_version
	    ENABLE TRIGGER product_version_immutable"
else
	trig=$(dbsql "$db" "SELECT sql FROM sqlite_master WHERE name =
	    'product_version_immutable'")
	dbsql "$db" "DROP TRIGGER product_version_immutable; $set_name;
	    $trig"
fi
dbsql "$db" "UPDATE manufacturer SET name = $(sq "$maker")"
tr --db "$db" show lumen-sandwich-70@1
check "the planted name is in the registry" grep -q 'touch PWNED-sh' "$T/out"

tr --db "$db" export --list
formats=$(awk '{ printf " --format %s", $1 }' "$T/out")
# shellcheck disable=SC2086
tr --db "$db" export lumen-sandwich-70@1 $formats --out "$T/x"
check "every format exports" [ "$rc" -eq 0 ]
mkdir "$T/x/bundle"
tar -xzf "$T"/x/*.tar.gz -C "$T/x/bundle"
nfiles=$(find "$T/x" -type f | wc -l)
check "the export and its bundle hold files ($nfiles)" [ "$nfiles" -gt 20 ]

# Every payload line: in a line-oriented file, text from the registry
# may stand only on the header's name/manufacturer line, after '#'.
bad=0
for f in $(find "$T/x" -type f \( -name '*.rad' -o -name '*.cal' -o \
    -name '*.dat' -o -name '*.pts' -o -name '*.sh' -o -name '*.csv' -o \
    -name '*.md' \)); do
	if grep -n 'PWNED' "$f" | grep -v \
	    -e '^[0-9]*:# name: X !touch PWNED-rad touch PWNED-sh echo' \
	    -e '^[0-9]*:# manufacturer: Evil !touch PWNED-cr touch PWNED-ls' \
	    -e '^[0-9]*:  name: X !touch PWNED-rad touch PWNED-sh echo' \
	    -e '^[0-9]*:  manufacturer: Evil !touch PWNED-cr touch' \
	    -e '^[0-9]*:# X !touch PWNED-rad touch PWNED-sh' \
	    -e '^1:# QA report: X !touch PWNED-rad touch PWNED-sh echo' \
	    -e '^[0-9]*:- manufacturer: Evil !touch PWNED-cr touch PWNED-ls$' \
	    >"$T/hits"; then
		echo "# $f:"; sed 's/^/#   /' "$T/hits"; bad=$((bad + 1))
	fi
done
check "no payload line outside the one header line of each file" \
    [ "$bad" -eq 0 ]
# Line-oriented files and the XML documents' one-line elements hold no
# other line break either (JSON and HTML keep a name as stored, escaped).
lines=$(find "$T/x" -type f \( -name '*.rad' -o -name '*.cal' -o \
    -name '*.dat' -o -name '*.pts' -o -name '*.sh' -o -name '*.csv' -o \
    -name '*.md' -o -name '*.svg' \))
cr=$(grep -l "$(printf '\r')" $lines)
check "no carriage return in any line-oriented file" [ -z "$cr" ]
ls=$(grep -l "$(printf '\342\200\250')" $lines)
check "no U+2028 in any line-oriented file" [ -z "$ls" ]
xl=$(grep -l "$(printf '\342\200\250')" "$T"/x/*.xml)
check "no U+2028 in the XML documents' Name and Manufacturer" [ -z "$xl" ]
check "the BSDF XML's Name is one line" grep -q \
    '<Name>X !touch PWNED-rad touch PWNED-sh echo' \
    "$T"/x/lumen-sandwich-70-v1.xml
check "the .rad header shows the name on one line" grep -qx \
    "# name: X !touch PWNED-rad touch PWNED-sh echo \"\$(touch PWNED-q)\"" \
    "$T"/x/lumen-sandwich-70-v1-trans-normal.rad
xmlok=1
for f in $(find "$T/x" -type f \( -name '*.xml' -o -name '*.svg' -o \
    -name '*.html' \)); do
	xmllint --noout "$f" 2>/dev/null || case $f in
		*.html) ;;
		*) echo "# not well-formed: $f"; xmlok=0 ;;
	esac
done
check "XML and SVG files stay well-formed" [ "$xmlok" = 1 ]
check "the JSON record parses and keeps the name as it is stored" \
    [ "$(jq -r .product.name "$T"/x/lumen-sandwich-70-v1.json)" = "$hname" ]

# Radiance's own reading of the files: stubs that, like oconv and
# xform, run every line starting with '!' (in the file's directory), and
# an rtrace/rcalc pair that answers one value per sensor.
mkdir "$T/bin"
cat >"$T/bin/oconv" <<'EOF'
#!/bin/sh
# Expand each scene file as Radiance does: '!' lines are commands.
for f in "$@"; do
	case $f in -*) continue ;; esac
	while IFS= read -r l || [ -n "$l" ]; do
		case $l in '!'*) sh -c "${l#!}" >/dev/null ;; esac
	done <"$f"
done
echo octree
EOF
cat >"$T/bin/xform" <<'EOF'
#!/bin/sh
for f in "$@"; do :; done
while IFS= read -r l || [ -n "$l" ]; do
	case $l in '!'*) sh -c "${l#!}" ;; *) printf '%s\n' "$l" ;; esac
done <"$f"
EOF
cat >"$T/bin/rtrace" <<'EOF'
#!/bin/sh
while read -r x y z dx dy dz; do echo "1 1 1"; done
EOF
cat >"$T/bin/rcalc" <<'EOF'
#!/bin/sh
awk '{ print 179 * (.265 * $1 + .670 * $2 + .065 * $3) }'
EOF
chmod +x "$T"/bin/*
# The stubs do run '!' lines: a file of our own proves it.
printf '!touch %s/stub-ran\n' "$T" >"$T/probe.rad"
PATH=$T/bin:$PATH oconv "$T/probe.rad" >/dev/null
check "the oconv stub runs '!' lines (else this test proves nothing)" \
    [ -f "$T/stub-ran" ]
run=$(ls "$T"/x/*-scene-run.sh)
(cd "$T" && PATH=$T/bin:$PATH sh "$run" >"$T/run.out" 2>"$T/run.err")
rc=$?
check "the scene's run script runs with the stubs" [ "$rc" -eq 0 ]
check "it prints the sensor table" grep -q '^desk1 ' "$T/run.out"
pw=$(find "$T" -name 'PWNED*')
check "nothing of the payload ran (no PWNED file)" [ -z "$pw" ]
[ -z "$pw" ] || echo "# $pw"

[ -n "${KEEP:-}" ] && cp -r "$T/x" "$KEEP"
exit "$nfail"
