# SPDX-License-Identifier: GPL-3.0-or-later
# Headless Blender (3.4) script behind scripts/make-fbx-fixtures.sh: imports BVH clips and
# exports them as one binary FBX, the way a user's tool chain would. Also makes the malformed
# fixtures (a mesh without a skeleton, an armature without animation).
#
#   blender --background --factory-startup --python scripts/blender/bvh_to_fbx.py -- \
#       --out OUT.fbx [--bvh-scale S] [--fbx-units units|none] [--reverse-take] \
#       [--axis-up Y|Z] [--simplify F] [--no-action] [--cube] IN.bvh [IN2.bvh ...]
#
# --bvh-scale S    metres per BVH unit: Blender then works in real metres (0.01 for cm BVH)
# --fbx-units      'units': data in metres, UnitScaleFactor = 100 (cm per unit) in the file;
#                  'none': data scaled to centimetres, UnitScaleFactor = 1
# --axis-up        the FBX's up axis: 'Y' (Blender's default, -Z forward) or 'Z' (Y forward,
#                  as 3ds Max writes); the reader must turn a Z-up file back to Y up
# --simplify F     Blender's key reduction (bake_anim_simplify_factor; its default is 1.0);
#                  0 keeps one key per frame on every curve
# --reverse-take   also export a second take: a copy of the first action played backwards
# --no-action      drop the imported animation: an armature in its rest pose, no takes
# --cube           export a cube mesh only (no armature)

import argparse
import sys

import bpy


def parse_args():
    argv = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
    p = argparse.ArgumentParser(prog='bvh_to_fbx.py')
    p.add_argument('--out', required=True)
    p.add_argument('--bvh-scale', type=float, default=1.0)
    p.add_argument('--fbx-units', choices=['units', 'none'], default='units')
    p.add_argument('--axis-up', choices=['Y', 'Z'], default='Y')
    p.add_argument('--simplify', type=float, default=0.0)
    p.add_argument('--reverse-take', action='store_true')
    p.add_argument('--no-action', action='store_true')
    p.add_argument('--cube', action='store_true')
    p.add_argument('bvh', nargs='*')
    return p.parse_args(argv)


def clear_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.unit_settings.system = 'METRIC'
    scene.unit_settings.scale_length = 1.0


def patch_bvh_importer():
    # Blender 3.4's BVH importer opens files with mode 'rU', which Debian's Python 3.11 no
    # longer accepts; give that module an open() that reads 'rU' as 'r' (same newline handling).
    import builtins
    from io_anim_bvh import import_bvh as module

    def open_compat(file, mode='r', *args, **kwargs):
        return builtins.open(file, mode.replace('U', ''), *args, **kwargs)

    module.open = open_compat


def import_bvh(path, scale):
    patch_bvh_importer()
    # Blender's defaults except: no fps scaling (keep one key per BVH frame), the scene takes
    # the clip's frame rate and length, rotations kept in the BVH's own Euler order.
    bpy.ops.import_anim.bvh(
        filepath=path,
        target='ARMATURE',
        global_scale=scale,
        frame_start=1,
        use_fps_scale=False,
        update_scene_fps=True,
        update_scene_duration=True,
        use_cyclic=False,
        rotate_mode='NATIVE',
        axis_forward='-Z',
        axis_up='Y',
    )
    return bpy.context.view_layer.objects.active


def reversed_copy(action):
    copy = action.copy()
    copy.name = action.name + '_reversed'
    copy.use_fake_user = True
    lo, hi = action.frame_range
    for fc in copy.fcurves:
        for kp in fc.keyframe_points:
            for attr in ('co', 'handle_left', 'handle_right'):
                v = getattr(kp, attr)
                v.x = lo + hi - v.x
        # keyframes must stay sorted by time
        points = sorted(((kp.co.x, kp.co.y) for kp in fc.keyframe_points))
        for kp, (x, y) in zip(fc.keyframe_points, points):
            kp.co.x, kp.co.y = x, y
            kp.handle_left = (x, y)
            kp.handle_right = (x, y)
            kp.interpolation = 'LINEAR'
        fc.update()
    return copy


def main():
    args = parse_args()
    clear_scene()
    scene = bpy.context.scene
    multi_take = False
    if args.cube:
        bpy.ops.mesh.primitive_cube_add(size=0.5)
    armatures = [import_bvh(path, args.bvh_scale) for path in args.bvh]
    if args.no_action:
        for ob in armatures:
            ob.animation_data_clear()
            for pb in ob.pose.bones:
                pb.location = (0, 0, 0)
                pb.rotation_quaternion = (1, 0, 0, 0)
                pb.rotation_euler = (0, 0, 0)
        for action in list(bpy.data.actions):
            bpy.data.actions.remove(action)
    # the scene's frame range is the clips' (Blender's importer only ever extends it, from
    # the factory 1..250 and one frame too far)
    ranges = [ob.animation_data.action.frame_range for ob in armatures
              if ob.animation_data and ob.animation_data.action]
    if ranges:
        scene.frame_start = int(round(min(r[0] for r in ranges)))
        scene.frame_end = int(round(max(r[1] for r in ranges)))
    if args.reverse_take:
        (ob,) = armatures
        reversed_copy(ob.animation_data.action)
        multi_take = True

    bpy.ops.object.select_all(action='SELECT')
    bpy.ops.export_scene.fbx(
        filepath=args.out,
        check_existing=False,
        use_selection=False,
        object_types={'ARMATURE', 'MESH', 'EMPTY'},
        # units and axes: Y up, -Z forward (Blender's defaults); 'units' keeps metres in the
        # data and says so with UnitScaleFactor = 100, 'none' writes centimetres
        apply_unit_scale=True,
        global_scale=1.0,
        apply_scale_options='FBX_SCALE_UNITS' if args.fbx_units == 'units' else 'FBX_SCALE_NONE',
        axis_forward='-Z' if args.axis_up == 'Y' else 'Y',
        axis_up=args.axis_up,
        bake_space_transform=False,
        # skeleton: Blender bones as FBX LimbNodes under a Null for the armature; End Sites
        # (bone tails) become '<bone>_end' leaf nodes
        add_leaf_bones=True,
        primary_bone_axis='Y',
        secondary_bone_axis='X',
        armature_nodetype='NULL',
        use_armature_deform_only=False,
        # animation: baked, one key per frame (before --simplify); an armature without an
        # action is written without any animation stack
        bake_anim=not args.no_action and not args.cube,
        bake_anim_use_all_bones=True,
        bake_anim_use_nla_strips=False,
        bake_anim_use_all_actions=multi_take,
        bake_anim_force_startend_keying=True,
        bake_anim_step=1.0,
        bake_anim_simplify_factor=args.simplify,
        use_metadata=True,
    )
    print('bvh_to_fbx: wrote', args.out, 'fps', scene.render.fps, 'frames', scene.frame_start, scene.frame_end)


main()
