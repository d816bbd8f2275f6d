#!/usr/bin/env bash
# Makes the rig fixtures in tests/fixtures/rigs/ (README.md there): the project's own humanoid
# designs (scripts/blender/rig_specs.py) built in Debian's Blender 3.4, run headless, and
# exported as binary FBX and GLB with a skinned low-poly body; one ASCII FBX (converted from the
# binary by scripts/fbx-to-ascii.mjs); the negative fixtures; a BVH;
# rigs.json, the designed numbers the tests compare with.
#
#   bash scripts/make-rig-fixtures.sh
#   (needs: blender python3-numpy; apt-get install blender python3-numpy)
#
# The 300,000-vertex GLB of the limits test is not kept here: scripts/make-big-rig.mjs writes
# it on demand. Blender is not needed to run the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=tests/fixtures/rigs
mkdir -p "$OUT"
source scripts/blender/run.sh
run_blender make_rigs.py --out "$OUT"
# Blender writes only binary FBX: the ASCII fixture is the Z-up mannequin rewritten as text
node scripts/fbx-to-ascii.mjs "$OUT/mannequin.fbx" "$OUT/mannequin-ascii.fbx"
ls -l "$OUT"
