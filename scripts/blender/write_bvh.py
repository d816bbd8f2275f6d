# SPDX-License-Identifier: GPL-3.0-or-later
# A BVH of a fixture rig's design (plain Python, no bpy): world-aligned joints, offsets from the
# bone heads in the reader's frame (Y up, facing +Z), centimetres. Blender's own BVH exporter
# is not used because it writes Z up and absolute position channels on every joint.
#
# Frame 1 is NOT the offsets' pose: it turns both upper arms 45 degrees down (an A-pose), so a
# reader that takes the first frame as the rest pose sees A-pose arms and one that takes the
# offsets sees a T-pose. Frame 2 bends the elbows as well, so frame 1 is not the only frame.

CM = 100.0


def write_bvh(path, bones, to_y_up, arm_turns, elbows):
    """bones: rig_specs bones (parents first); arm_turns: {bone: Z rotation, degrees}; elbows: bent in frame 2."""
    children = {}
    for b in bones:
        children.setdefault(b['parent'], []).append(b)
    heads = {b['name']: to_y_up(b['head']) for b in bones}
    order = []
    lines = ['HIERARCHY']

    def joint(b, depth):
        pad = '\t' * depth
        parent = heads.get(b['parent'], [0.0, 0.0, 0.0])
        off = [CM * (h - p) for h, p in zip(heads[b['name']], parent)]
        lines.append('%s%s %s' % (pad, 'ROOT' if depth == 0 else 'JOINT', b['name']))
        lines.append(pad + '{')
        lines.append('%s\tOFFSET %.6f %.6f %.6f' % (pad, *off))
        root = depth == 0
        lines.append(pad + '\tCHANNELS ' + ('6 Xposition Yposition Zposition ' if root else '3 ') +
                     'Zrotation Xrotation Yrotation')
        order.append(b['name'])
        kids = children.get(b['name'], [])
        for c in kids:
            joint(c, depth + 1)
        if not kids:
            tail = to_y_up(b['tail'])
            lines.append(pad + '\tEnd Site')
            lines.append(pad + '\t{')
            lines.append('%s\t\tOFFSET %.6f %.6f %.6f' % (pad, *[CM * (t - h) for t, h in zip(tail, heads[b['name']])]))
            lines.append(pad + '\t}')
        lines.append(pad + '}')

    for r in children[None]:
        joint(r, 0)
    frames = []
    for elbow in (0.0, 30.0):
        values = []
        for name in order:
            if name == order[0]:
                values += [0.0, 0.0, 0.0]
            z = arm_turns.get(name, 0.0)
            if elbow and name in elbows:
                z = elbow
            values += [z, 0.0, 0.0]
        frames.append(' '.join('%.6f' % v for v in values))
    lines += ['MOTION', 'Frames: %d' % len(frames), 'Frame Time: 0.033333'] + frames
    with open(path, 'w') as f:
        f.write('\n'.join(lines) + '\n')
