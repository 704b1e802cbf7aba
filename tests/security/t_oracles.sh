# t_oracles.sh - finding 5 of issue 12: existence oracles.  The same
# requests on two registries, one where version 2 exists but is not
# published (a) and one where it does not exist (b), must answer
# byte-identical status and body to anyone who may not see it: the API,
# the catalog's pages, the report files (also when the worker has the
# version's report cached from its owner's request on the same
# connection), downloads and reviews.  And a manufacturer submitting a
# slug held only by another manufacturer's unpublished version is
# refused without learning the owner.
. tests/cli/lib.sh
. tests/security/lib.sh
# One registry, in two states (so that it runs on PostgreSQL too, one
# database at a time): b first, then a, once version 2 is submitted.
db=$(newdb)
setup_registry "$db"

# fetch URL [CURL-ARGS...]: "STATUS" then the body, to stdout.  A first
# request with $MFR's token (the owner) on the same connection, so that
# the worker (--threads 1) has built what the owner may see.
fetch() {
	url=$1; shift
	curl -s -o /dev/null -H "Authorization: Bearer $MFR" --max-time 60 \
	    "$url" --next -s -o "$T/fb" -w '%{http_code}\n' --max-time 60 \
	    "$@" "$url"
	cat "$T/fb"
}
U="/api/v1/products/$P/versions/2
/api/v1/products/$P/versions/2/exports/json
/api/v1/products/$P/versions/2/exports/bsdf-xml
/products/$P/versions/2
/products/$P/versions/2/report/transmittance.svg
/products/$P/versions/2/report/btdf-0-0.png
/products/$P/versions/2/report/btdf-0-0.exr
/products/$P/versions/2/report/nope.svg"
for s in b a; do
	if [ "$s" = a ]; then
		tr --db "$db" submit "$EX/manifest.json"
		check "registry a: version 2 submitted, unpublished" \
		    [ "$rc" -eq 0 ]
	fi
	start_server "$s" "$db" --threads 1 || { notok "server $s starts"; finish; }
	i=0
	for u in $U; do
		i=$((i + 1))
		fetch "$B$u" >"$T/$s-anon-$i"
		fetch "$B$u" -H "Authorization: Bearer $OTH" >"$T/$s-oth-$i"
	done
	curl -s -o "$T/fb" -w '%{http_code}\n' --max-time 60 \
	    -H "Authorization: Bearer $OTH" -H 'Content-Type: application/json' \
	    -d '{"action": "withdraw", "reason": "x"}' \
	    "$B/api/v1/products/$P/versions/2/review" >"$T/$s-review"
	cat "$T/fb" >>"$T/$s-review"
	stop_server
done
i=0
for u in $U; do
	i=$((i + 1))
	check "$u: a reader's 404 is byte-identical to 'does not exist'" \
	    cmp -s "$T/a-anon-$i" "$T/b-anon-$i"
	check "$u: another manufacturer's too" cmp -s "$T/a-oth-$i" "$T/b-oth-$i"
	check "$u: it is a 404" [ "$(head -n 1 "$T/a-anon-$i")" = 404 ]
done
check "a review by another manufacturer: byte-identical to 'does not exist'" \
    cmp -s "$T/a-review" "$T/b-review"

# A slug held only by lumen-panels' unpublished version.
mkdir "$T/sec"
cp -R "$EX"/. "$T/sec"
jq '.product.slug = "secret-panel"' "$EX/manifest.json" >"$T/sec/manifest.json"
tr --db "$db" submit "$T/sec/manifest.json"
check "lumen-panels holds secret-panel, unpublished" [ "$rc" -eq 0 ]
jq '.product.slug = "secret-panel" | .manufacturer.slug = "other-co" |
    .manufacturer.name = "Other Co"' "$EX/manifest.json" >"$T/sec/manifest.json"
(cd "$T/sec" && tar czf "$T/sec.tgz" .)
start_server c "$db" --threads 1 || { notok "server c starts"; finish; }
before=$(dbsum "$db")
req -H "Authorization: Bearer $OTH" -H 'Content-Type: application/gzip' \
    --data-binary "@$T/sec.tgz" "$B/api/v1/submissions"
echo "# $(jq -r .error.message "$T/body")"
check "other-co submitting the taken slug: 403" [ "$code" = 403 ]
check "the refusal does not name the owner" sh -c "! grep -q 'lumen' '$T/body'"
check "the registry is unchanged" [ "$(dbsum "$db")" = "$before" ]
# A published product of lumen-panels: the same answer, but for its slug.
jq '.manufacturer.slug = "other-co" | .manufacturer.name = "Other Co"' \
    "$EX/manifest.json" >"$T/sec/manifest.json"
(cd "$T/sec" && tar czf "$T/pub.tgz" .)
req -H "Authorization: Bearer $OTH" -H 'Content-Type: application/gzip' \
    --data-binary "@$T/pub.tgz" "$B/api/v1/submissions"
sed "s/$P/secret-panel/g" "$T/body" >"$T/pub-body"
req -H "Authorization: Bearer $OTH" -H 'Content-Type: application/gzip' \
    --data-binary "@$T/sec.tgz" "$B/api/v1/submissions"
check "a published product's slug is refused alike" \
    [ "$code" = 403 ] && cmp -s "$T/pub-body" "$T/body"
stop_server
finish
