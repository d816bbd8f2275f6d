#!/usr/bin/env bash
# Build SeaweedFS's `weed` (the S3-compatible object store the server-pg tests start) once per
# machine, into a cache folder outside the repository: CI runs in a fresh clone on the same
# machine, so an in-repo folder would be rebuilt (about 6 minutes on 2 cores) on every run.
# SPDX-License-Identifier: GPL-3.0-or-later
#
#   bash scripts/build-weed.sh        prints the binary's path; builds it only when missing
#
# `go install ...@version` is refused (the module's go.mod has replace directives), so the
# module is downloaded through the Go module proxy, copied writable and built in place.
set -euo pipefail

WEED_VERSION="${DUET_WEED_VERSION:-v0.0.0-20261109003541-7506e5f91cd6}"
CACHE="${DUET_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/duet}"
OUT="$CACHE/weed/$WEED_VERSION"
BIN="$OUT/weed"

if [ -x "$BIN" ] && "$BIN" version >/dev/null 2>&1; then echo "$BIN"; exit 0; fi

command -v go >/dev/null 2>&1 || { echo "build-weed: go is missing (Go >= 1.24 needed)" >&2; exit 1; }
mkdir -p "$OUT"
# One build at a time per machine (two CI runs or a test and setup may race here).
exec 9>"$OUT/.lock"
flock 9
if [ -x "$BIN" ] && "$BIN" version >/dev/null 2>&1; then echo "$BIN"; exit 0; fi

t0=$SECONDS
echo "build-weed: downloading seaweedfs $WEED_VERSION" >&2
DIR=$(go mod download -json "github.com/seaweedfs/seaweedfs@$WEED_VERSION" \
  | sed -n 's/^[[:space:]]*"Dir": "\(.*\)",\{0,1\}$/\1/p' | head -n1)
[ -n "$DIR" ] && [ -d "$DIR" ] || { echo "build-weed: go mod download gave no folder" >&2; exit 1; }
SRC="$OUT/src"
rm -rf "$SRC"
cp -r "$DIR" "$SRC"
chmod -R u+w "$SRC"
echo "build-weed: building (several minutes)" >&2
(cd "$SRC" && go build -o "$BIN.partial" ./weed)
mv "$BIN.partial" "$BIN"
rm -rf "$SRC"
echo "build-weed: built $BIN in $((SECONDS - t0)) s" >&2
echo "$BIN"
