#!/usr/bin/env bash
# Makes the FBX prop fixtures in tests/fixtures/props/ (README.md there): a carried crate, a
# static stool and a file with no mesh, built in Debian's Blender 3.4 run headless
# (scripts/blender/make_props.py), with props.json (Blender's own vertex positions per frame);
# the crate rewritten as ASCII FBX by scripts/fbx-to-ascii.mjs.
#
#   bash scripts/make-prop-fixtures.sh      (needs: blender, node; apt-get install blender)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=tests/fixtures/props
mkdir -p "$OUT"
source scripts/blender/run.sh
run_blender make_props.py --out "$OUT"
node scripts/fbx-to-ascii.mjs "$OUT/crate.fbx" "$OUT/crate-ascii.fbx"
ls -l "$OUT"
