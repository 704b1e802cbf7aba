#!/bin/sh
# storage.sh - a full disk, a read-only registry, an unwritable export
# directory: each must give a clear error and leave nothing half-written.
# Usage: sh tests/reliability/storage.sh BUILD_DIR
#
# How each is made, as root (chmod does not stop root):
#   disk full     a small tmpfs (mount -t tmpfs -o size=...), with a
#                 filler file; without mount, RLIMIT_FSIZE (ulimit -f)
#                 with SIGXFSZ ignored, so that writes fail with EFBIG
#   read-only     a read-only bind mount of the registry's directory
#                 (mount --bind, then mount -o remount,bind,ro)
# Not root: the same through chmod a-w.  Root where mount is refused:
# the read-only cases are skipped (said so).  TR_STORAGE_NOMOUNT=1 acts
# as if mount were refused.
set -u
build=${1:-build}
top=$(cd "$(dirname "$0")/../.." && pwd)
case $build in /*) ;; *) build=$top/$build ;; esac
bin=$build/transreg
T=$(mktemp -d)
mounts=
cleanup() {
	for m in $mounts; do umount "$m" 2>/dev/null; done
	chmod -R u+w "$T" 2>/dev/null
	rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
. "$top/tests/reliability/lib.sh"
man=$EX/manifest.json
root=
[ "$(id -u)" = 0 ] && root=1

# tmpfs DIR SIZE: mount a tmpfs of SIZE on DIR; false if refused.
tmpfs() {
	mkdir -p "$1"
	[ -n "$root" ] && [ -z "${TR_STORAGE_NOMOUNT:-}" ] &&
	    mount -t tmpfs -o "size=$2,mode=755" tmpfs "$1" \
	    2>/dev/null || return 1
	mounts="$1 $mounts"
}
# readonly SRC DST: DST shows SRC read-only; false if that cannot be done.
readonly_view() {
	mkdir -p "$2"
	if [ -z "$root" ]; then
		rmdir "$2" && ln -s "$1" "$2" && chmod -R a-w "$1"
		return
	fi
	[ -z "${TR_STORAGE_NOMOUNT:-}" ] || return 1
	mount --bind "$1" "$2" 2>/dev/null || return 1
	mounts="$2 $mounts"
	mount -o remount,bind,ro "$2" 2>/dev/null || return 1
	! touch "$2/.probe" 2>/dev/null
}
# notmp DIR: no temporary or half-written file is left in DIR.
notmp() { [ -z "$(find "$1" -name '*.tmp' 2>/dev/null)" ]; }

# A full export, as the reference for "nothing half-written".
"$bin" --db "$T/ref.db" init >/dev/null 2>&1
"$bin" --db "$T/ref.db" submit "$man" >/dev/null 2>&1
"$bin" --db "$T/ref.db" export lumen-sandwich-70 --format trans-normal \
    --format transdata --format json --format bundle --out "$T/refx" \
    >/dev/null 2>&1 || notok "a reference export"
ref=$(vshape "$T/ref.db" | head -n 1 | cut -d'|' -f3-)

# --- Disk full: the registry on a 4 MiB tmpfs, which fills after a few
# submissions of the 288 KiB example (an empty registry and the
# write-ahead log of its creation take about 1.6 MiB of it).
full=$T/full
how="a 4 MiB tmpfs"
if ! tmpfs "$full" 4m; then
	how="ulimit -f (RLIMIT_FSIZE, SIGXFSZ ignored)"
	mkdir -p "$full"
fi
# submit_full ARGS: transreg under the disk-full mechanism.
run_full() {
	if [ "$how" = "a 4 MiB tmpfs" ]; then
		"$bin" "$@"
	else
		(trap '' XFSZ; ulimit -f 8192; exec "$bin" "$@")
	fi
}
db=$full/reg.db
run_full --db "$db" init >/dev/null 2>"$T/err"
check "disk full ($how): init" [ $? -eq 0 -a -f "$db" ]
[ -s "$T/err" ] && sed 's/^/#   /' "$T/err"
i=0
rc=0
while [ $i -lt 20 ]; do
	i=$((i + 1))
	run_full --db "$db" submit "$man" >"$T/out" 2>"$T/err"
	rc=$?
	[ $rc -ne 0 ] && break
done
stored=$(nversions "$db")
[ "$rc" -eq 1 ] && [ "$stored" -ge 1 ]
check "disk full: submit $i fails with exit 1 ($stored stored first)" \
    [ $? -eq 0 ]
msg=$(head -n 1 "$T/err")
echo "#   $msg"
# (With ulimit -f, SQLite says only "disk I/O error" for EFBIG.)
if grep -qiE 'disk is full|no space|too large|disk I/O error' "$T/err"; then
	ok "disk full: the error says the disk is full"
else
	notok "disk full: the error says the disk is full"
fi
if consistent "$db" "$ref" >"$T/why"; then
	ok "disk full: registry intact, $stored whole versions"
else
	notok "disk full: registry intact ($(head -n 1 "$T/why"))"
fi
check "disk full: verify passes" sh -c \
    '"$0" --db "$1" verify -q >/dev/null 2>&1' "$bin" "$db"
check "disk full: reads still work (list)" sh -c \
    '"$0" --db "$1" list >/dev/null 2>&1' "$bin" "$db"
# An export into the full disk: fails, and leaves no partial file (with
# ulimit -f these small files would fit: see the 64 KiB case below).
if [ "$how" = "a 4 MiB tmpfs" ]; then
	"$bin" --db "$db" export lumen-sandwich-70 --format trans-normal \
	    --format json --out "$full/x" >"$T/out" 2>"$T/err"
	rc=$?
	echo "#   $(head -n 1 "$T/err")"
	check "disk full: export fails with exit 1" [ "$rc" -eq 1 ]
	check "disk full: export leaves no .tmp file" notmp "$full"
fi
# Room again: the next submit succeeds.
for m in $mounts; do
	[ "$m" = "$full" ] && mount -o remount,size=16m "$full"
done
rm -rf "$full/x"
"$bin" --db "$db" submit "$man" >/dev/null 2>"$T/err"
check "disk full: with room again, the next submit is stored" [ $? -eq 0 ]

# An export directory that fills part way: on a 64 KiB disk the small
# files fit and the 320 KiB bundle does not.  The files written are
# whole, the one that failed is absent, no .tmp is left.
xfull=$T/xfull
if tmpfs "$xfull" 64k; then
	xrun() { "$bin" "$@"; }
else
	mkdir -p "$xfull"
	xrun() { (trap '' XFSZ; ulimit -f 128; exec "$bin" "$@"); }
fi
xrun --db "$T/ref.db" export lumen-sandwich-70 --format trans-normal \
    --format transdata --format json --format bundle --out "$xfull" \
    >"$T/out" 2>"$T/err"
rc=$?
echo "#   $(head -n 1 "$T/err")"
check "export dir fills: exit 1" [ "$rc" -eq 1 ]
check "export dir fills: no .tmp file left" notmp "$xfull"
bad=
for f in "$xfull"/*; do
	[ -e "$f" ] || continue
	cmp -s "$f" "$T/refx/$(basename "$f")" || bad="$bad $(basename "$f")"
done
nleft=$(ls "$xfull" | wc -l)
[ -z "$bad" ] && [ "$nleft" -ge 1 ] &&
    [ ! -e "$xfull/lumen-sandwich-70-v1.tar.gz" ]
check "export dir fills: the $nleft files written are whole, the bundle is \
absent${bad:+, not:$bad}" [ $? -eq 0 ]

# --- A read-only registry.
mkdir -p "$T/rw"
"$bin" --db "$T/rw/reg.db" init >/dev/null 2>&1
"$bin" --db "$T/rw/reg.db" submit "$man" >/dev/null 2>&1
if readonly_view "$T/rw" "$T/ro"; then
	sum=$(sqlite3 "$T/rw/reg.db" .dump | sha256sum)
	files=$(ls -a "$T/rw" | tr '\n' ' ')
	"$bin" --db "$T/ro/reg.db" submit "$man" >"$T/out" 2>"$T/err"
	rc=$?
	echo "#   $(head -n 1 "$T/err")"
	check "read-only registry: submit fails with exit 1" [ "$rc" -eq 1 ]
	if grep -qiE 'read-only|readonly' "$T/err"; then
		ok "read-only registry: the error says read-only"
	else
		notok "read-only registry: the error says read-only"
	fi
	check "read-only registry: nothing printed as stored" [ ! -s "$T/out" ]
	check "read-only registry: unchanged" \
	    [ "$(sqlite3 "$T/rw/reg.db" .dump | sha256sum)" = "$sum" ]
	check "read-only registry: no file created beside it" \
	    [ "$(ls -a "$T/rw" | tr '\n' ' ')" = "$files" ]
	"$bin" --db "$T/ro/reg.db" init >"$T/out" 2>"$T/err"
	check "read-only registry: init fails with exit 1" [ $? -eq 1 ]
else
	ok "read-only registry: # SKIP no read-only mount here"
fi

# --- An unwritable export directory.
mkdir -p "$T/exrw"
if readonly_view "$T/exrw" "$T/exro"; then
	"$bin" --db "$T/ref.db" export lumen-sandwich-70 --format json \
	    --format bundle --out "$T/exro" >"$T/out" 2>"$T/err"
	rc=$?
	echo "#   $(head -n 1 "$T/err")"
	check "unwritable export directory: exit 1" [ "$rc" -eq 1 ]
	if grep -qiE 'read-only|permission' "$T/err"; then
		ok "unwritable export directory: the error says why"
	else
		notok "unwritable export directory: the error says why"
	fi
	check "unwritable export directory: nothing written" \
	    [ -z "$(ls -A "$T/exrw")" ]
	"$bin" --db "$T/ref.db" export lumen-sandwich-70 --format json \
	    --out "$T/exro/sub" >"$T/out" 2>"$T/err"
	[ $? -eq 1 ] && [ -z "$(ls -A "$T/exrw")" ]
	check "unwritable export directory: a subdirectory is refused too" \
	    [ $? -eq 0 ]
else
	ok "unwritable export directory: # SKIP no read-only mount here"
fi
: >"$T/afile"
"$bin" --db "$T/ref.db" export lumen-sandwich-70 --format json \
    --out "$T/afile" >"$T/out" 2>"$T/err"
[ $? -eq 1 ] && grep -q 'not a directory' "$T/err"
check "export --out naming a file: exit 1, 'not a directory'" [ $? -eq 0 ]
summary storage
