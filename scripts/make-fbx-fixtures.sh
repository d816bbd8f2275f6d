#!/usr/bin/env bash
# Makes the FBX test fixtures in tests/fixtures/fbx/ from the project's own demo scene:
# the source BVH clips (scripts/make-fbx-source-bvh.mjs) are imported into Debian's Blender 3.4,
# run headless, and exported as binary FBX (scripts/blender/bvh_to_fbx.py).
#
#   bash scripts/make-fbx-fixtures.sh        (needs: node, blender — apt-get install blender)
#
# two-bone-ascii.fbx is not made here: it is hand-written (see tests/fixtures/fbx/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=tests/fixtures/fbx
mkdir -p "$OUT"

node scripts/make-fbx-source-bvh.mjs "$OUT"

source scripts/blender/run.sh
fbx() { run_blender bvh_to_fbx.py "$@"; }

# one character: data in metres, UnitScaleFactor 100 (Blender's "FBX Units Scale")
fbx --out "$OUT/demo-lead.fbx" --fbx-units units "$OUT/demo-lead.bvh"
# two characters (two armatures, same bone names): data in centimetres, UnitScaleFactor 1
fbx --out "$OUT/demo-duet.fbx" --fbx-units none "$OUT/demo-lead.bvh" "$OUT/demo-follow.bvh"
# Z up, two takes: the clip and the same clip played backwards
fbx --out "$OUT/demo-lead-takes-zup.fbx" --axis-up Z --reverse-take "$OUT/demo-lead.bvh"
# malformed: a cube and no skeleton; an armature with no action, exported without animation
fbx --out "$OUT/no-skeleton.fbx" --cube
fbx --out "$OUT/no-animation.fbx" --no-action "$OUT/demo-lead.bvh"

ls -l "$OUT"
