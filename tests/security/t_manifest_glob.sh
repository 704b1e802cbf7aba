# t_manifest_glob.sh - finding 4 of issue 12: manifest patterns reach
# outside the upload.  Patterns in 'files' that could match '..'
# ('.[.]', '.?', '\.\.'), absolute ones, and ones through a symbolic
# link to outside are refused, and no error names a file outside the
# manifest's directory; through the server too (its upload directory
# under $TMPDIR, with '.[.]/.[.]/etc/*' reaching /etc before the fix).
. tests/cli/lib.sh
. tests/security/lib.sh
db=$(newdb)
setup_registry "$db"
before=$(dbsum "$db")

# A submission in $T/w/sub, with a file beside it that it must not see.
mkdir -p "$T/w/sub" "$T/w/outside-dir"
cp -R "$EX"/. "$T/w/sub"
echo secret >"$T/w/outside-secret.txt"
echo secret >"$T/w/outside-dir/outside-file.txt"
ln -s "$T/w/outside-dir" "$T/w/sub/link"
# with_pattern PAT: the example with the BTDF's first file as PAT.
with_pattern() {
	jq --arg p "$1" '(.measurements[] | select(.files) | .files) |= [$p] + .[1:]' \
	    "$EX/manifest.json" >"$T/w/sub/manifest.json"
}
# Each pattern must be refused, naming no file outside.
for pat in '.[.]/*.txt' '.?/*.txt' '\.\./*.txt' '.[.]/outside-dir/*' \
    'btdf/.[.]/.[.]/*.txt' '/etc/host*' 'link/*' 'link/outside-*'; do
	with_pattern "$pat"
	(cd "$T/w/sub" && "$TRANSREG_BIN" --db "$db" submit manifest.json) \
	    >"$T/out" 2>"$T/err"
	rc=$?
	check "pattern '$pat': refused" [ "$rc" -eq 1 ]
	check "pattern '$pat': the error names no file outside" \
	    sh -c "! grep -q 'outside-secret\|outside-file\|$T/w/outside' '$T/err'"
	check "pattern '$pat': the error names the field" \
	    grep -q 'measurements\[[0-9]*\]\.files\[0\]' "$T/err"
done
check "the registry is unchanged" [ "$(dbsum "$db")" = "$before" ]
with_pattern 'btdf/t0*-c0.txt'
(cd "$T/w/sub" && "$TRANSREG_BIN" --db "$db" submit manifest.json) \
    >"$T/out" 2>"$T/err"
check "a pattern inside still works" [ $? -eq 0 ]
before=$(dbsum "$db")

# Through the server: the upload's directory is $TMPDIR/transreg-upload-*,
# so '.[.]/.[.]/etc/*' would reach /etc; here TMPDIR is $T/tmp, and
# $T/etc/ODBCDataSources is what it would find.
tmp=$T/tmp
mkdir -p "$tmp" "$T/etc"
echo secret >"$T/etc/ODBCDataSources"
TMPDIR=$tmp start_server s "$db" --threads 1 || { notok "server starts"; finish; }
mkdir "$T/up"
cp -R "$EX"/. "$T/up"
for pat in '.[.]/.[.]/etc/*' '.[.]/*' '.?/.?/etc/host*'; do
	jq --arg p "$pat" '(.measurements[] | select(.files) | .files) |= [$p] + .[1:]' \
	    "$EX/manifest.json" >"$T/up/manifest.json"
	(cd "$T/up" && tar czf "$T/up.tgz" .)
	req -H "Authorization: Bearer $MFR" -H 'Content-Type: application/gzip' \
	    --data-binary "@$T/up.tgz" "$B/api/v1/submissions"
	check "upload with '$pat': 422" [ "$code" = 422 ]
	jq -r .error.message "$T/body" >"$T/msg"
	echo "# $(cat "$T/msg")"
	check "upload with '$pat': names no file outside" \
	    sh -c "! grep -q '\.\./\|ODBC\|hostname\|passwd\|transreg-upload' '$T/msg'"
	check "upload with '$pat': refused before it is expanded (no oracle)" \
	    sh -c "! grep -q 'no file matches' '$T/msg'"
done
check "the registry is unchanged by the uploads" [ "$(dbsum "$db")" = "$before" ]
stop_server
finish
