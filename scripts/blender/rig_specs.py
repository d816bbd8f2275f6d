# SPDX-License-Identifier: GPL-3.0-or-later
# The fixture rigs' designs, as plain data (no bpy): four humanoids of different naming
# conventions, proportions and rest poses, and a snake. make_rigs.py builds them in Blender.
#
# Coordinates are Blender's: metres, Z up, the character faces -Y, its left side is +X.
# A bone is (id, parent id, head, tail, radius, deform, weight); its joint is its head.

import math

# proportions as fractions of the height H (hip, knee, ankle: joint heights; shoulder: the
# upper-arm joint's height and half-width). 'build' scales every radius.
PROPORTIONS = {
    'average': dict(hip=0.51, shoulder_h=0.815, shoulder_w=0.105, neck=0.835, head=0.875,
                    hip_w=0.052, upper_arm=0.172, forearm=0.155, hand=0.10, build=1.0),
    'tall': dict(hip=0.52, shoulder_h=0.815, shoulder_w=0.102, neck=0.835, head=0.875,
                 hip_w=0.050, upper_arm=0.175, forearm=0.158, hand=0.10, build=1.05),
    # long torso, short legs, wide shoulders: the head stays the same share of the height
    'stocky': dict(hip=0.44, shoulder_h=0.80, shoulder_w=0.125, neck=0.825, head=0.865,
                   hip_w=0.062, upper_arm=0.16, forearm=0.145, hand=0.095, build=1.35),
    'slim': dict(hip=0.535, shoulder_h=0.82, shoulder_w=0.095, neck=0.84, head=0.88,
                 hip_w=0.046, upper_arm=0.175, forearm=0.16, hand=0.10, build=0.8),
}

SIDES = (('L', 1.0), ('R', -1.0))


def mixamo_names(part, side):
    s = {'L': 'Left', 'R': 'Right', None: ''}[side]
    table = {
        'hips': 'Hips', 'spine0': 'Spine', 'spine1': 'Spine1', 'spine2': 'Spine2', 'neck': 'Neck',
        'head': 'Head', 'head_top': 'HeadTop_End', 'shoulder': s + 'Shoulder', 'upper_arm': s + 'Arm',
        'forearm': s + 'ForeArm', 'hand': s + 'Hand', 'thigh': s + 'UpLeg', 'shin': s + 'Leg',
        'foot': s + 'Foot', 'toe': s + 'ToeBase', 'toe_end': s + 'Toe_End',
    }
    return 'mixamorig:' + table[part]


def mannequin_names(part, side):
    s = {'L': '_l', 'R': '_r', None: ''}[side]
    table = {
        'root': 'root', 'hips': 'pelvis', 'spine0': 'spine_01', 'spine1': 'spine_02', 'spine2': 'spine_03',
        'neck': 'neck_01', 'head': 'head', 'shoulder': 'clavicle', 'upper_arm': 'upperarm',
        'upper_arm_twist': 'upperarm_twist_01', 'forearm': 'lowerarm', 'forearm_twist': 'lowerarm_twist_01',
        'hand': 'hand', 'thigh': 'thigh', 'thigh_twist': 'thigh_twist_01', 'shin': 'calf',
        'shin_twist': 'calf_twist_01', 'foot': 'foot', 'toe': 'ball',
    }
    return table[part] + s


def rigify_names(part, side):
    # Rigify's deform bones of a metarig pruned to two torso bones: the neck and head keep
    # Rigify's own numbers (spine.004, spine.006), so .002, .003 and .005 are missing
    s = {'L': '.L', 'R': '.R', None: ''}[side]
    table = {
        'hips': 'DEF-spine', 'spine0': 'DEF-spine.001', 'neck': 'DEF-spine.004', 'head': 'DEF-spine.006',
        'shoulder': 'DEF-shoulder', 'upper_arm': 'DEF-upper_arm', 'forearm': 'DEF-forearm',
        'hand': 'DEF-hand', 'thigh': 'DEF-thigh', 'shin': 'DEF-shin', 'foot': 'DEF-foot', 'toe': 'DEF-toe',
    }
    return table[part] + s


def vrm_names(part, side):
    s = {'L': 'left', 'R': 'right', None: ''}[side]
    table = {
        'hips': 'hips', 'spine0': 'spine', 'spine1': 'chest', 'spine2': 'upperChest', 'neck': 'neck',
        'head': 'head', 'shoulder': 'Shoulder', 'upper_arm': 'UpperArm', 'forearm': 'LowerArm',
        'hand': 'Hand', 'thigh': 'UpperLeg', 'shin': 'LowerLeg', 'foot': 'Foot', 'toe': 'Toes',
        'thumb0': 'ThumbMetacarpal', 'thumb1': 'ThumbProximal', 'thumb2': 'ThumbDistal',
        'index0': 'IndexProximal', 'index1': 'IndexIntermediate', 'index2': 'IndexDistal',
        'middle0': 'MiddleProximal', 'middle1': 'MiddleIntermediate', 'middle2': 'MiddleDistal',
    }
    name = table[part]
    return s + name if side else name


# name: (naming, height m, proportions, arm angle below horizontal in degrees, spine bones,
#        extras). Extras: head_top/toe_end leaf joints, twist bones, fingers, a ground root.
RIGS = {
    'mixamo': dict(names=mixamo_names, height=1.75, prop='average', arm_down=0, spine=3,
                   head_top=True, toe_end=True),
    'mannequin': dict(names=mannequin_names, height=1.85, prop='tall', arm_down=45, spine=3,
                      twist=True, root=True),
    'rigify': dict(names=rigify_names, height=1.55, prop='stocky', arm_down=40, spine=1),
    'vrm': dict(names=vrm_names, height=1.68, prop='slim', arm_down=0, spine=3, fingers=True),
}


def add(v, w, k=1.0):
    return tuple(a + k * b for a, b in zip(v, w))


def humanoid(spec):
    """The bones of one humanoid design, parents first."""
    H, P = spec['height'], PROPORTIONS[spec['prop']]
    b = P['build']
    name = spec['names']
    bones = []

    def bone(part, side, parent, head, tail, radius, deform=True):
        bones.append(dict(name=name(part, side), parent=parent, head=head, tail=tail,
                          radius=radius * H * b, deform=deform))
        return bones[-1]['name']

    pelvis_z = (P['hip'] + 0.025) * H
    root = bone('root', None, None, (0, 0, 0), (0, 0.15 * H, 0), 0, deform=False) if spec.get('root') else None
    # the hips bone runs up from the pelvis centre; the spine bones share the rest to the neck
    n = spec['spine']
    chest_top = P['neck'] * H
    spine_base = pelvis_z + 0.06 * H
    hips = bone('hips', None, root, (0, 0, pelvis_z), (0, 0, spine_base), 0.085)
    parent = hips
    for k in range(n):
        z0 = spine_base + (chest_top - spine_base) * k / n
        z1 = spine_base + (chest_top - spine_base) * (k + 1) / n
        parent = bone('spine%d' % k, None, parent, (0, 0, z0), (0, 0, z1), 0.08 + 0.005 * k)
    chest = parent
    neck = bone('neck', None, chest, (0, 0, chest_top), (0, 0, P['head'] * H), 0.03)
    head = bone('head', None, neck, (0, 0, P['head'] * H), (0, 0, H), 0.06)
    if spec.get('head_top'):
        bone('head_top', None, head, (0, 0, H), (0, 0, H + 0.05 * H), 0, deform=False)

    down = math.radians(spec['arm_down'])
    for side, sx in SIDES:
        arm = (sx * math.cos(down), 0.0, -math.sin(down))
        sh = (sx * P['shoulder_w'] * H, 0.0, P['shoulder_h'] * H)
        clav = bone('shoulder', side, chest, (sx * 0.02 * H, 0, P['shoulder_h'] * H - 0.01 * H), sh, 0.025)
        elbow = add(sh, arm, P['upper_arm'] * H)
        wrist = add(elbow, arm, P['forearm'] * H)
        upper = bone('upper_arm', side, clav, sh, elbow, 0.032)
        if spec.get('twist'):
            bone('upper_arm_twist', side, upper, add(sh, arm, 0.5 * P['upper_arm'] * H), elbow, 0, deform=True)
        fore = bone('forearm', side, upper, elbow, wrist, 0.026)
        if spec.get('twist'):
            bone('forearm_twist', side, fore, add(elbow, arm, 0.5 * P['forearm'] * H), wrist, 0, deform=True)
        hand_tip = add(wrist, arm, P['hand'] * H)
        hand = bone('hand', side, fore, wrist, hand_tip, 0.022)
        if spec.get('fingers'):
            fingers(bone, side, hand, wrist, arm, sx, P['hand'] * H)

        hip_j = (sx * P['hip_w'] * H, 0, P['hip'] * H)
        ankle_z = 0.045 * H
        knee = (sx * P['hip_w'] * H, -0.005 * H, ankle_z + 0.49 * (P['hip'] * H - ankle_z))
        ankle = (sx * P['hip_w'] * H, 0.01 * H, ankle_z)
        toe_r = 0.014
        ball = (sx * P['hip_w'] * H, -0.085 * H, toe_r * H * b)
        toe_tip = (sx * P['hip_w'] * H, -0.125 * H, toe_r * H * b)
        thigh = bone('thigh', side, hips, hip_j, knee, 0.05)
        if spec.get('twist'):
            bone('thigh_twist', side, thigh, mid(hip_j, knee), knee, 0)
        shin = bone('shin', side, thigh, knee, ankle, 0.038)
        if spec.get('twist'):
            bone('shin_twist', side, shin, mid(knee, ankle), ankle, 0)
        # no thicker than the toe: the tube must not dip below the ground at the ball
        foot = bone('foot', side, shin, ankle, ball, toe_r)
        toe = bone('toe', side, foot, ball, toe_tip, toe_r)
        if spec.get('toe_end'):
            bone('toe_end', side, toe, toe_tip, add(toe_tip, (0, -0.03 * H, 0)), 0, deform=False)
    return bones


def mid(a, c):
    return tuple(0.5 * (x + y) for x, y in zip(a, c))


def fingers(bone, side, hand, wrist, arm, sx, hand_len):
    """Thumb, index and middle: three bones each, spread along the front (-Y) of the palm."""
    seg = (0.30, 0.22, 0.18)
    for finger, start, spread, bend in (('index', 0.55, -0.018, 0), ('middle', 0.57, 0.0, 0),
                                        ('thumb', 0.12, -0.03, 0.6)):
        base = add(add(wrist, arm, start * hand_len), (0, spread, 0))
        # the thumb points forward and out of the palm
        d = (arm[0] * math.cos(bend), -math.sin(bend), arm[2] * math.cos(bend))
        parent, head = hand, base
        for k in range(3):
            tail = add(head, d, seg[k] * hand_len * (0.8 if finger == 'thumb' else 1.0))
            parent = bone('%s%d' % (finger, k), side, parent, head, tail, 0.0075)
            head = tail


def snake(segments=12, length=3.0):
    """A chain of bones along -Y on the ground: no limbs at all."""
    bones = []
    parent = None
    for k in range(segments):
        head = (0, -length * k / segments, 0.05)
        tail = (0, -length * (k + 1) / segments, 0.05)
        bones.append(dict(name='segment_%02d' % k, parent=parent, head=head, tail=tail,
                          radius=0.05 * (1 - 0.5 * k / segments), deform=True))
        parent = bones[-1]['name']
    return bones


def quadruped(length=1.2, height=0.7):
    """A four-legged tree: a level spine, neck and head in front, a tail, four two-bone legs."""
    bones = []

    def bone(name, parent, head, tail, radius):
        bones.append(dict(name=name, parent=parent, head=head, tail=tail, radius=radius, deform=True))
        return name

    z = height
    back = (0, length / 2, z)
    parent = bone('pelvis', None, back, (0, length / 4, z), 0.09)
    for k in range(3):
        y0, y1 = length / 4 - k * length / 4, length / 4 - (k + 1) * length / 4
        parent = bone('spine_%d' % k, parent, (0, y0, z), (0, y1, z), 0.1)
    neck = bone('neck', parent, (0, -length / 2, z), (0, -length / 2 - 0.2, z + 0.2), 0.06)
    bone('head', neck, (0, -length / 2 - 0.2, z + 0.2), (0, -length / 2 - 0.45, z + 0.15), 0.07)
    bone('tail', 'pelvis', back, (0, length / 2 + 0.5, z + 0.1), 0.03)
    for end, owner, y in (('front', parent, -length / 2 + 0.05), ('back', 'pelvis', length / 2 - 0.05)):
        for side, sx in SIDES:
            x = sx * 0.15
            upper = bone('leg_%s_upper.%s' % (end, side), owner, (x, y, z), (x, y, z / 2), 0.045)
            bone('leg_%s_lower.%s' % (end, side), upper, (x, y, z / 2), (x, y, 0.035), 0.035)
    return bones
