// FBX (binary 6.1+, ASCII 7.x) -> the plain Prop of prop-file.js: the file's first mesh, placed
// where its node is, animated where the file's first take moves that node (or a parent of it).
// three's FBXLoader is prepared exactly as the capture and rig readers prepare it (fbx.js
// loadWithThree); the world is turned into Y up and metres as the capture reader turns it
// (axisMatrix, UnitScaleFactor), so a prop and a clip from the same file line up.
import { axisMatrix, bindTracks } from './fbx.js';
import { loadWithThree, toU8 } from './fbx-loader.js';
import { readFBXHeader } from './fbx-header.js';
import { takeSpan } from './fbx-take.js';
import { FormatError } from './errors.js';

/** fbxProp(bytes, file, { fps, maxFrames }) -> { kind, box, frameTime, frameCount, pose, vertices } */
export function fbxProp(bytes, file, { fps = 30, maxFrames = 100000 } = {}) {
  const u8 = toU8(bytes);
  let header;
  try {
    header = readFBXHeader(u8, file);
  } catch (e) {
    throw new FormatError(`is not a readable FBX (${e.reason ?? e.message.replace(`${file}: `, '')})`, { file });
  }
  const root = loadWithThree(u8, header, file);
  let mesh = null;
  root.traverse((o) => {
    if (!mesh && o.isMesh && o.geometry?.attributes?.position?.count) mesh = o;
  });
  if (!mesh) throw new FormatError('has no mesh to use as a prop', { file });

  const clip = root.animations?.[0];
  const stack = header.stacks.find((s) => s.name === clip?.name) ?? header.stacks[0];
  const { start, stop } = clip ? takeSpan(stack, clip) : { start: 0, stop: 0 };
  const frameCount = clip ? Math.floor((stop - start) * fps + 1e-6) + 1 : 1;
  if (frameCount > maxFrames) throw new FormatError(`its animation is too long (${frameCount} frames)`, { file });
  const A = axisMatrix(header.globals);
  const unit = (header.globals.UnitScaleFactor > 0 ? header.globals.UnitScaleFactor : 1) / 100;

  // per frame: the node's world matrix in Y-up metres, G = unit A L (3x3) and t = unit A t_file
  const bound = clip ? bindTracks(root, clip) : [];
  const world = new Float64Array(frameCount * 12);
  for (let f = 0; f < frameCount; f++) {
    for (const { node, prop, interpolant } of bound) node[prop].fromArray(interpolant.evaluate(start + f / fps));
    root.updateMatrixWorld(true);
    const e = mesh.matrixWorld.elements;
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 3; c++)
        world[f * 12 + 3 * r + c] =
          unit * (A[3 * r] * e[4 * c] + A[3 * r + 1] * e[4 * c + 1] + A[3 * r + 2] * e[4 * c + 2]);
      world[f * 12 + 9 + r] = unit * (A[3 * r] * e[12] + A[3 * r + 1] * e[13] + A[3 * r + 2] * e[14]);
    }
  }
  return {
    kind: frameCount > 1 ? 'moving' : 'fixed',
    ...rigidPose(world, frameCount, meshPoints(mesh)),
    frameTime: 1 / fps,
    frameCount,
  };
}

// the mesh's corners, welded (FBXLoader writes unindexed triangle corners), in its node's frame
function meshPoints(mesh) {
  const pos = mesh.geometry.attributes.position;
  const seen = new Set(),
    out = [];
  for (let i = 0; i < pos.count; i++) {
    const p = [pos.getX(i), pos.getY(i), pos.getZ(i)];
    const key = p.map((v) => Math.round(v * 1e6)).join();
    if (seen.has(key)) continue;
    seen.add(key);
    out.push(...p);
  }
  return out;
}

// World matrices G_f (linear part with the node's scale) -> a rotation per frame and the scale
// moved into the points (the first frame's column lengths: a prop is rigid); a mirroring turn
// (left-handed file axes) mirrors the points instead, so the pose stays a rotation.
function rigidPose(world, frameCount, points) {
  const sc = [0, 1, 2].map((c) => Math.hypot(world[c], world[3 + c], world[6 + c]) || 1);
  const pose = new Float64Array(world);
  for (let f = 0; f < frameCount; f++)
    for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) pose[f * 12 + 3 * r + c] /= sc[c];
  const det =
    pose[0] * (pose[4] * pose[8] - pose[5] * pose[7]) -
    pose[1] * (pose[3] * pose[8] - pose[5] * pose[6]) +
    pose[2] * (pose[3] * pose[7] - pose[4] * pose[6]);
  if (det < 0) {
    sc[0] = -sc[0];
    for (let f = 0; f < frameCount; f++) for (let r = 0; r < 3; r++) pose[f * 12 + 3 * r] = -pose[f * 12 + 3 * r];
  }
  const vertices = Float64Array.from(points, (v, i) => v * sc[i % 3]);
  const box = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
  for (let i = 0; i < vertices.length; i++) {
    box.min[i % 3] = Math.min(box.min[i % 3], vertices[i]);
    box.max[i % 3] = Math.max(box.max[i % 3], vertices[i]);
  }
  return { box, pose, vertices };
}
