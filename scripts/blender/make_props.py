# Makes the FBX prop fixtures (tests/fixtures/props/, README.md there) in Blender 3.4, headless:
#   blender --background --factory-startup --python scripts/blender/make_props.py -- --out DIR
# crate.fbx: a 0.5 x 0.3 x 0.4 m box carried 1 m and turned 90 degrees over 31 frames at 30 fps;
# stool.fbx: a static 12-sided cylinder (r 0.2 m, 0.45 m high) placed and turned 30 degrees;
# no-mesh.fbx: a Null and nothing to use as a prop. props.json: what Blender itself says of them
# (per frame, the world positions of each mesh's vertices in Y-up metres: Blender (x, y, z) ->
# (x, z, -y), the exporter's axis_up Y / axis_forward -Z), for the tests to compare the reader with.
import argparse
import json
import math
import os
import sys

import bpy

FPS = 30


def parse_args():
    argv = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
    p = argparse.ArgumentParser(prog='make_props.py')
    p.add_argument('--out', required=True)
    return p.parse_args(argv)


def clear_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = FPS
    scene.frame_start = 1
    scene.frame_end = 1
    return scene


def y_up(v):
    return [round(v[0], 6), round(v[2], 6), round(-v[1], 6)]


def world_vertices(ob):
    return [y_up(ob.matrix_world @ v.co) for v in ob.data.vertices]


def export(path, animated):
    bpy.ops.object.select_all(action='SELECT')
    bpy.ops.export_scene.fbx(
        filepath=path,
        check_existing=False,
        use_selection=False,
        object_types={'MESH', 'EMPTY'},
        apply_unit_scale=True,
        global_scale=1.0,
        apply_scale_options='FBX_SCALE_UNITS',  # metres in the data, UnitScaleFactor 100
        axis_forward='-Z',
        axis_up='Y',
        bake_space_transform=False,
        bake_anim=animated,
        bake_anim_use_all_bones=False,
        bake_anim_use_nla_strips=False,
        bake_anim_use_all_actions=False,
        bake_anim_force_startend_keying=True,
        bake_anim_step=1.0,
        bake_anim_simplify_factor=0.0,
        use_metadata=True,
    )


def crate(out):
    scene = clear_scene()
    scene.frame_end = 31
    bpy.ops.mesh.primitive_cube_add(size=1.0)
    ob = bpy.context.active_object
    ob.name = 'crate'
    for v in ob.data.vertices:  # the size in the mesh, the object unscaled
        v.co.x *= 0.5
        v.co.y *= 0.3
        v.co.z *= 0.4
    ob.location = (0.0, -1.0, 0.6)
    ob.rotation_euler = (0.0, 0.0, 0.0)
    ob.keyframe_insert('location', frame=1)
    ob.keyframe_insert('rotation_euler', frame=1)
    ob.location = (1.0, -0.5, 0.9)
    ob.rotation_euler = (0.0, 0.0, math.radians(90))
    ob.keyframe_insert('location', frame=31)
    ob.keyframe_insert('rotation_euler', frame=31)
    frames = []
    for f in range(1, 32):
        scene.frame_set(f)
        frames.append(world_vertices(ob))
    export(os.path.join(out, 'crate.fbx'), True)
    return {'name': 'crate', 'fps': FPS, 'frames': frames}


def stool(out):
    clear_scene()
    bpy.ops.mesh.primitive_cylinder_add(vertices=12, radius=0.2, depth=0.45, location=(1.5, 0.5, 0.225))
    ob = bpy.context.active_object
    ob.name = 'stool'
    ob.rotation_euler = (0.0, 0.0, math.radians(30))
    bpy.context.view_layer.update()
    frames = [world_vertices(ob)]
    export(os.path.join(out, 'stool.fbx'), False)
    return {'name': 'stool', 'fps': FPS, 'frames': frames}


def no_mesh(out):
    clear_scene()
    bpy.ops.object.empty_add(location=(0.0, 0.0, 1.0))
    bpy.context.active_object.name = 'marker'
    export(os.path.join(out, 'no-mesh.fbx'), False)


def main():
    args = parse_args()
    os.makedirs(args.out, exist_ok=True)
    facts = {'crate.fbx': crate(args.out), 'stool.fbx': stool(args.out)}
    no_mesh(args.out)
    with open(os.path.join(args.out, 'props.json'), 'w') as f:
        json.dump(facts, f, separators=(',', ':'))
    print('make_props: wrote', ', '.join(sorted(facts)), 'no-mesh.fbx, props.json in', args.out)


main()
