// The rig worker: reading a user's character (three's GLTFLoader/FBXLoader parse a whole file
// in one go, a second or more for an FBX), mapping it onto a capture character and fitting
// the motion onto it for every frame all run here, so the page never freezes.
//
// Requests (page -> worker), answered by id with { id, ok: true, ... } or { id, ok: false, error, code }:
//   { type: 'read', id, key, bytes, file, source? }  -> { rig, mapping?, mapError? }
//        (the rig is kept under `key` for later 'motion' requests; source: a character's
//         name, joints, unitMeters, channelCount for autoMap)
//   { type: 'motion', id, key, character, targetToSource, jointToVertex, frames, frameMap,
//     positions?, vertices, floorY, scale, segmentScale, limbIK, plants?, solverFrameMap? }
//     -> { frames, quaternions, hipsLocal, world, hips, restPositions }
//        (positions: solved vertex track; without it the naive rotation copy. The rig's bones
//         grow with the character's scale and segment scales as the solver's targets do,
//         core/rig/scale-rig.js; restPositions: its joints' rest offsets, 3 per joint; limbIK:
//         wrists and ankles put on the solved ones by two-bone IK, core/rig/pose.js; plants: the
//         solver's plant phases, solverFrameMap its frames' scene frames: the foot lock, given
//         on a rig of other proportions than the capture's, core/rig/pose.js footLockAt)
//   { type: 'drop', key }  forgets a rig
// Progress of a long 'motion': { type: 'progress', id, fraction }.
import { readRig } from '../../../core/rig/read-rig.js';
import { autoMap } from '../../../core/rig/mapping.js';
import { footLockAt, rigTransfer, rigMotion } from '../../../core/rig/pose.js';
import { scaleRig } from '../../../core/rig/scale-rig.js';

const rigs = new Map(); // key -> Rig
const CHUNK = 120; // frames per piece of a motion fit, so progress is posted as it goes

function fitMotion(msg) {
  const loaded = rigs.get(msg.key);
  if (!loaded) throw new Error('the rig is no longer loaded');
  const rig = scaleRig(loaded, msg.character, msg.targetToSource, msg.scale ?? 1, msg.segmentScale ?? {});
  const tr = rigTransfer(msg.character, rig, msg.targetToSource, msg.jointToVertex);
  const F = msg.frames,
    J = rig.joints.length,
    V = msg.vertices;
  const quaternions = new Float64Array(F * J * 4),
    hipsLocal = new Float64Array(F * 3);
  const world = new Float64Array(F * J * 3);
  const lock = msg.positions && msg.plants ? footLockAt(msg.plants, msg.solverFrameMap, msg.frameMap) : null;
  for (let f0 = 0; f0 < F; f0 += CHUNK) {
    const n = Math.min(CHUNK, F - f0);
    const part = rigMotion(tr, {
      frames: n,
      refFrameOf: (f) => msg.frameMap[f0 + f],
      vertices: V,
      floorY: msg.floorY,
      positions: msg.positions ? msg.positions.subarray(f0 * V * 3, (f0 + n) * V * 3) : null,
      limbIK: !!msg.limbIK,
      footLock: lock && ((f) => lock(f0 + f)),
    });
    // rigMotion keeps each quaternion in the previous frame's hemisphere; do the same across pieces
    if (f0 > 0) {
      for (let t = 0; t < J; t++) {
        const a = ((f0 - 1) * J + t) * 4,
          b = t * 4;
        let dot = 0;
        for (let k = 0; k < 4; k++) dot += quaternions[a + k] * part.quaternions[b + k];
        if (dot >= 0) continue;
        for (let f = 0; f < n; f++) for (let k = 0; k < 4; k++) part.quaternions[(f * J + t) * 4 + k] *= -1;
      }
    }
    quaternions.set(part.quaternions, f0 * J * 4);
    hipsLocal.set(part.hipsLocal, f0 * 3);
    world.set(part.world, f0 * J * 3);
    self.postMessage({ type: 'progress', id: msg.id, fraction: (f0 + n) / F });
  }
  return {
    reply: {
      frames: F,
      quaternions,
      hipsLocal,
      world,
      hips: tr.hips,
      restPositions: Float64Array.from(rig.joints.flatMap((j) => j.restLocal.position)),
    },
    transfer: [quaternions.buffer, hipsLocal.buffer, world.buffer],
  };
}

async function handle(msg) {
  if (msg.type === 'read') {
    const rig = await readRig(msg.bytes, { file: msg.file });
    rigs.set(msg.key, rig);
    let mapping = null,
      mapError = null;
    if (msg.source) {
      try {
        mapping = autoMap(msg.source, rig);
      } catch (e) {
        mapError = e?.message ?? String(e);
      }
    }
    return { reply: { rig, mapping, mapError } };
  }
  if (msg.type === 'motion') return fitMotion(msg);
  if (msg.type === 'drop') {
    rigs.delete(msg.key);
    return null;
  }
  throw new Error(`unknown rig request ${msg.type}`);
}

self.onmessage = async (e) => {
  const msg = e.data || {};
  try {
    const out = await handle(msg);
    if (out && msg.id !== undefined) self.postMessage({ id: msg.id, ok: true, ...out.reply }, out.transfer ?? []);
  } catch (err) {
    self.postMessage({ id: msg.id, ok: false, error: err?.message ?? String(err), code: err?.code ?? null });
  }
};
