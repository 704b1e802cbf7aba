#!/bin/sh
# deps.sh - install the Debian packages transreg needs, only those missing.
# Usage: sh tools/deps.sh [extra-group...]   groups: build (default), fuzz,
#   pg (the PostgreSQL server and client, for make check-pg), reliability
#   (valgrind, and clang for its fuzz run: make reliability), browser
#   (chromium, for tests/cli/t_browser.sh; also in the default set, as
#   make check runs that test), bench (wrk, and lighttpd as the
#   static-file baseline, and the PostgreSQL server for the scale-out
#   rows: make bench, make bench-scale)
# Runs apt-get only when something is missing, so it is cheap to call
# from every make target.
set -eu

pkgs="build-essential make pkg-config libsqlite3-dev sqlite3 libjansson-dev libsodium-dev nettle-dev jq libcgal-dev libgmp-dev libmpfr-dev libarchive-dev libxml2-dev libxml2-utils libpq-dev libhidapi-dev libopenimageio-dev libmicrohttpd-dev libcurl4-openssl-dev curl man-db groff-base bsdextrautils"
# make check runs the browser test (tests/cli/t_browser.sh): headless
# Chromium against the server.
pkgs="$pkgs chromium"
# and cuts the plots out of its screenshot with oiiotool.
pkgs="$pkgs openimageio-tools"
# The signature tests verify every signed export with the real minisign.
pkgs="$pkgs minisign"
# The mirror test replays a registry's answers, tampered, from a fake
# server in Python (tests/cli/fake_registry.py).
pkgs="$pkgs python3"
for g in "$@"; do
	case $g in
	build) ;;
	fuzz) pkgs="$pkgs clang libclang-rt-dev" ;;
	pg) pkgs="$pkgs postgresql postgresql-client" ;;
	reliability) pkgs="$pkgs valgrind clang libclang-rt-dev util-linux" ;;
	browser) pkgs="$pkgs chromium openimageio-tools" ;;
	bench) pkgs="$pkgs wrk lighttpd sqlite3 jq postgresql postgresql-client" ;;
	*) echo "deps.sh: unknown group '$g'" >&2; exit 2 ;;
	esac
done

missing=
for p in $pkgs; do
	if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'ok installed'; then
		missing="$missing $p"
	fi
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" != 0 ]; then
	echo "deps.sh: missing Debian packages:$missing (run as root, or install them)" >&2
	exit 1
fi
echo "deps.sh: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends $missing >/dev/null
