# SPDX-License-Identifier: GPL-3.0-or-later
# Headless Blender (3.4) script behind scripts/make-rig-fixtures.sh: builds the fixture rigs
# of rig_specs.py (armature + one low-poly skinned body: a tube per bone, explicit weights)
# and exports each as binary FBX and GLB; also the negative fixtures and rigs.json, the
# designed numbers the tests compare the reader with (taken from Blender, not from the reader).
#
#   blender -b --factory-startup --python scripts/blender/make_rigs.py -- --out DIR

import argparse
import json
import math
import os
import sys

import bpy
from mathutils import Vector

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rig_specs  # noqa: E402
from write_bvh import write_bvh  # noqa: E402

SIDES_PER_RING = 8
RINGS = (0.0, 0.5, 1.0)  # along each bone; the head ring blends with the parent bone


def parse_args():
    argv = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
    p = argparse.ArgumentParser(prog='make_rigs.py')
    p.add_argument('--out', required=True)
    return p.parse_args(argv)


def clear_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.scene.unit_settings.system = 'METRIC'
    bpy.context.scene.unit_settings.scale_length = 1.0


def build_armature(name, bones):
    data = bpy.data.armatures.new(name)
    ob = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(ob)
    bpy.context.view_layer.objects.active = ob
    bpy.ops.object.mode_set(mode='EDIT')
    for b in bones:
        eb = data.edit_bones.new(b['name'])
        eb.head, eb.tail, eb.roll = b['head'], b['tail'], 0.0
        eb.use_deform = b['deform']
        if b['parent']:
            eb.parent = data.edit_bones[b['parent']]
            eb.use_connect = False
    bpy.ops.object.mode_set(mode='OBJECT')
    return ob


def frame(d):
    """Two unit vectors perpendicular to d (and to each other)."""
    d = Vector(d).normalized()
    helper = Vector((0, 0, 1)) if abs(d.z) < 0.9 else Vector((1, 0, 0))
    u = d.cross(helper).normalized()
    return u, d.cross(u).normalized()


def body_mesh(bones):
    """One tube per bone with a radius: vertices, triangles, {vertex: [(bone, weight)]}."""
    by_name = {b['name']: b for b in bones}
    twist_of = {b['parent']: b['name'] for b in bones if b['radius'] == 0 and b['deform'] and b['parent']}
    verts, faces, weights = [], [], []
    for b in bones:
        if b['radius'] <= 0:
            continue
        head, tail = Vector(b['head']), Vector(b['tail'])
        u, v = frame(tail - head)
        parent = by_name.get(b['parent'])
        blend = parent if parent and parent['deform'] and parent['radius'] > 0 else None
        first = len(verts)
        for t in RINGS:
            c = head.lerp(tail, t)
            for k in range(SIDES_PER_RING):
                a = 2 * math.pi * k / SIDES_PER_RING
                verts.append(c + b['radius'] * (math.cos(a) * u + math.sin(a) * v))
                if t == 0.0 and blend:
                    weights.append([(b['name'], 0.5), (blend['name'], 0.5)])
                elif t > 0.0 and b['name'] in twist_of:
                    weights.append([(b['name'], 0.5), (twist_of[b['name']], 0.5)])
                else:
                    weights.append([(b['name'], 1.0)])
        caps = len(verts)
        verts += [head, tail]
        weights += [list(weights[first]), list(weights[caps - 1])]
        n = SIDES_PER_RING
        for r in range(len(RINGS) - 1):
            for k in range(n):
                a, c = first + r * n + k, first + r * n + (k + 1) % n
                faces += [(a, c, c + n), (a, c + n, a + n)]
        last = first + (len(RINGS) - 1) * n
        for k in range(n):
            faces.append((caps, first + (k + 1) % n, first + k))
            faces.append((caps + 1, last + k, last + (k + 1) % n))
    return verts, faces, weights


def build_mesh(name, verts, faces):
    me = bpy.data.meshes.new(name)
    me.from_pydata([tuple(v) for v in verts], [], faces)
    for p in me.polygons:
        p.use_smooth = True
    me.update()
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def skin(mesh_ob, arm_ob, weights):
    groups = {}
    for i, ws in enumerate(weights):
        for bone, w in ws:
            g = groups.get(bone) or mesh_ob.vertex_groups.new(name=bone)
            groups[bone] = g
            g.add([i], w, 'REPLACE')
    mesh_ob.parent = arm_ob
    mod = mesh_ob.modifiers.new('Armature', 'ARMATURE')
    mod.object = arm_ob


def export_fbx(path, units='units', up='Y'):
    bpy.ops.export_scene.fbx(
        filepath=path, check_existing=False, use_selection=False,
        object_types={'ARMATURE', 'MESH', 'EMPTY'},
        apply_unit_scale=True, global_scale=1.0,
        apply_scale_options='FBX_SCALE_UNITS' if units == 'units' else 'FBX_SCALE_NONE',
        axis_forward='-Z' if up == 'Y' else 'Y', axis_up=up, bake_space_transform=False,
        add_leaf_bones=False, primary_bone_axis='Y', secondary_bone_axis='X',
        armature_nodetype='NULL', use_armature_deform_only=False,
        mesh_smooth_type='OFF', use_mesh_modifiers=False, use_tspace=False,
        bake_anim=False, use_metadata=True,
    )


def export_glb(path, skins=True):
    bpy.ops.export_scene.gltf(
        filepath=path, check_existing=False, export_format='GLB', use_selection=False,
        export_yup=True, export_apply=False, export_texcoords=False, export_normals=True,
        export_colors=False, export_materials='NONE', export_skins=skins,
        export_def_bones=False, export_animations=False, export_morph=False,
    )


def to_y_up(p):
    """Blender (Z up, facing -Y) -> the reader's frame (Y up, facing +Z)."""
    return [round(p[0], 6), round(p[2], 6), round(-p[1], 6)]


def make_rig(out, name, bones, fbx_units='units', fbx_up='Y', body=True):
    clear_scene()
    arm = build_armature(name, bones)
    entry = {'joints': [{'name': b['name'], 'parent': b['parent'], 'head': to_y_up(b['head']),
                         'tail': to_y_up(b['tail']), 'radius': round(b['radius'], 6)} for b in bones]}
    if body:
        verts, faces, weights = body_mesh(bones)
        mesh = build_mesh(name + '_body', verts, faces)
        skin(mesh, arm, weights)
        zs = [v.z for v in verts]
        entry.update(vertices=len(verts), triangles=len(faces), height=round(max(zs) - min(zs), 6))
    export_fbx(os.path.join(out, name + '.fbx'), fbx_units, fbx_up)
    export_glb(os.path.join(out, name + '.glb'))
    return entry


def make_negatives(out):
    # a mesh and no skeleton at all
    clear_scene()
    bones = rig_specs.humanoid(rig_specs.RIGS['mixamo'])
    verts, faces, _ = body_mesh(bones)
    build_mesh('statue', verts, faces)
    export_fbx(os.path.join(out, 'no-skeleton.fbx'))
    export_glb(os.path.join(out, 'no-skeleton.glb'))
    # an armature and a mesh that is not bound to it
    clear_scene()
    build_armature('unbound', bones)
    build_mesh('unbound_body', verts, faces)
    export_fbx(os.path.join(out, 'no-skin.fbx'))
    export_glb(os.path.join(out, 'no-skin.glb'))
    # an armature and nothing else
    clear_scene()
    build_armature('bones_only', bones)
    export_glb(os.path.join(out, 'skeleton-only.glb'))


def main():
    args = parse_args()
    os.makedirs(args.out, exist_ok=True)
    manifest = {}
    units = {'mixamo': ('none', 'Y'), 'mannequin': ('units', 'Z')}
    for name, spec in rig_specs.RIGS.items():
        fbx_units, fbx_up = units.get(name, ('units', 'Y'))
        manifest[name] = make_rig(args.out, name, rig_specs.humanoid(spec), fbx_units, fbx_up)
        manifest[name].update(design_height=spec['height'], arm_down=spec['arm_down'],
                              fbx_units=fbx_units, fbx_up=fbx_up)
    manifest['snake'] = make_rig(args.out, 'snake', rig_specs.snake())
    manifest['quadruped'] = make_rig(args.out, 'quadruped', rig_specs.quadruped())
    # the mixamo design as a BVH in centimetres whose first frame holds the arms in an A-pose
    turns = {'mixamorig:LeftArm': -45.0, 'mixamorig:RightArm': 45.0}
    elbows = ('mixamorig:LeftForeArm', 'mixamorig:RightForeArm')
    write_bvh(os.path.join(args.out, 'mixamo-apose.bvh'), rig_specs.humanoid(rig_specs.RIGS['mixamo']),
              to_y_up, turns, elbows)
    make_negatives(args.out)
    with open(os.path.join(args.out, 'rigs.json'), 'w') as f:
        json.dump(manifest, f, indent=1)
    print('make_rigs: wrote', sorted(os.listdir(args.out)))


main()
