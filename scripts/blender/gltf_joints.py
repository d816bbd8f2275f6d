# SPDX-License-Identifier: GPL-3.0-or-later
# Headless Blender (3.4) script: imports a GLB with Blender's own glTF importer and writes, as
# JSON, what an animator gets: every armature (by the name of the skinned mesh on it), its bone
# names, how many mesh vertices each bone deforms, and the world position of every bone's head
# (the joint) at the given animation frames, in glTF's axes (Y up, metres). The glTF export
# test (tests/e2e/gltf-rig.test.js) compares these with the solver's joints.
#
#   blender -b --factory-startup --python scripts/blender/gltf_joints.py -- \
#       --glb FILE.glb --out joints.json --fps 120 --frames 0,100,400

import argparse
import json
import sys

import bpy
import numpy

# Debian's Blender 3.4 importer still says np.bool, gone since NumPy 1.24 (Debian ships newer):
# the alias it meant is Python's bool
if 'bool' not in numpy.__dict__:
    numpy.bool = bool


def parse_args():
    argv = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
    p = argparse.ArgumentParser(prog='gltf_joints.py')
    p.add_argument('--glb', required=True)
    p.add_argument('--out', required=True)
    p.add_argument('--fps', type=int, required=True)
    p.add_argument('--frames', required=True, help='comma list of animation frames (0 = time 0)')
    return p.parse_args(argv)


def to_gltf(v):
    # the importer turns glTF's Y up into Blender's Z up: (x, y, z) -> (x, -z, y)
    return [v.x, v.z, -v.y]


def main():
    args = parse_args()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    # keys land on whole Blender frames when the scene runs at the file's frame rate
    scene.render.fps = args.fps
    scene.render.fps_base = 1.0
    bpy.ops.import_scene.gltf(filepath=args.glb)
    frames = [int(f) for f in args.frames.split(',')]
    # the importer's first key is at Blender frame (time * fps) + its frame offset: read it off the action
    starts = [a.frame_range[0] for a in bpy.data.actions]
    first = min(starts) if starts else 0.0
    characters = {}
    for obj in scene.objects:
        if obj.type != 'MESH':
            continue
        arm = obj.find_armature()
        if arm is None:
            continue
        weighted = {}
        for g in obj.vertex_groups:
            weighted[g.name] = 0
        names = {g.index: g.name for g in obj.vertex_groups}
        for v in obj.data.vertices:
            for ge in v.groups:
                if ge.weight > 0.5:
                    weighted[names[ge.group]] += 1
        characters[obj.name] = {
            'armature': arm.name,
            'bones': [b.name for b in arm.data.bones],
            'weightedVertices': weighted,
            'frames': {},
        }
    for f in frames:
        scene.frame_set(int(round(first)) + f)
        bpy.context.view_layer.update()
        for name, c in characters.items():
            arm = scene.objects[c['armature']]
            c['frames'][str(f)] = {pb.name: to_gltf(arm.matrix_world @ pb.head) for pb in arm.pose.bones}
    with open(args.out, 'w') as fh:
        json.dump({'firstFrame': first, 'fps': scene.render.fps, 'characters': characters}, fh)
    print(f'gltf_joints: {len(characters)} armatures, frames {frames}, first key at {first}')


main()
