// duet retarget --target C=FILE [--map C=mapping.json]: the users' rigs of the retargeted
// characters (read, mapped, validated before anything is solved) and, after the solve, their
// motions, files and measures (computed in memory: nothing is written unless all of it worked).
import fs from 'node:fs';
import path from 'node:path';
import '../../core/rig/node-file-reader.js';
import { writeBVH } from '../../core/formats/bvh.js';
import { readRig } from '../../core/rig/read-rig.js';
import { autoMap, validateMapping } from '../../core/rig/mapping.js';
import { footLockAt, rigMotion, rigTransfer } from '../../core/rig/pose.js';
import { rigCharacter, rigGLB } from '../../core/rig/export-rig.js';
import { scaleRig } from '../../core/rig/scale-rig.js';
import { penetrationMaxMm, rigBoneErrorPct, rigMeasures, rigVertexPositions } from '../../core/rig/measures.js';
import { rigRestPose } from '../../core/rig/rig.js';
import { hasOwnProportions } from '../../core/rig/solve-defaults.js';
import { exportTimes, exportVertexPositions } from '../../core/solver/export-frames.js';
import { naiveRetarget } from '../../core/solver/naive-retarget.js';

/** The character index of C (an index or a name), as --segment-scale takes it. */
export function characterIndex(key, characters, option) {
  const c = /^\d+$/.test(key) ? Number(key) : characters.findIndex((ch) => ch.name === key);
  const known = characters.map((ch, i) => `${i}: ${ch.name}`).join(', ');
  if (!(c >= 0 && c < characters.length)) throw new Error(`${option}: no character '${key}' (${known})`);
  return c;
}

function readBytes(file, what) {
  try {
    return fs.readFileSync(file);
  } catch (e) {
    throw new Error(`cannot read ${what} ${file}: ${e.code === 'ENOENT' ? 'no such file' : e.message}`, { cause: e });
  }
}

/** A rig file -> Rig, every error naming the file. */
export async function loadRig(file) {
  const bytes = readBytes(file, 'the rig');
  const rig = await readRig(bytes, { file: path.basename(file) });
  rig.file = file;
  return rig;
}

/** A mapping file (the JSON `duet map` prints) -> its object, errors naming the file. */
export function loadMapping(file) {
  const text = readBytes(file, 'the mapping').toString('utf8');
  try {
    return JSON.parse(text);
  } catch (e) {
    throw new Error(`${file}: not a JSON mapping (${e.message})`, { cause: e });
  }
}

/**
 * parseTargets(targetItems, mapItems, scene) -> per character { file, rig, mapping,
 * targetToSource } or null. Throws naming the file for a rig with no skeleton, a non-humanoid
 * skeleton or a mapping with joints that do not exist.
 */
export async function parseTargets(targetItems = [], mapItems = [], scene) {
  const targets = scene.characters.map(() => null);
  const split = (item, option) => {
    const m = /^([^=]+)=(.+)$/.exec(item);
    if (!m) throw new Error(`${option} '${item}' is not C=FILE`);
    return [characterIndex(m[1], scene.characters, option), m[2]];
  };
  const maps = new Map(mapItems.map((item) => split(item, '--map')));
  for (const item of targetItems) {
    const [c, file] = split(item, '--target');
    if (targets[c]) throw new Error(`--target: character '${scene.characters[c].name}' has two targets`);
    const rig = await loadRig(file);
    const ch = scene.characters[c];
    let mapping;
    const mapFile = maps.get(c);
    try {
      mapping = mapFile ? loadMapping(mapFile) : autoMap(ch, rig);
    } catch (e) {
      throw new Error(`${file}: ${e.message}`, { cause: e });
    }
    let targetToSource;
    try {
      targetToSource = validateMapping(mapping, ch, rig);
    } catch (e) {
      throw new Error(`${mapFile ?? file}: ${e.message}`, { cause: e });
    }
    targets[c] = { file, rig, mapping, targetToSource };
  }
  for (const c of maps.keys()) {
    if (!targets[c]) throw new Error(`--map: character '${scene.characters[c].name}' has no --target`);
  }
  return targets;
}

/**
 * rigOutputs(scene, input, positions, targets, { exportFps, end, plants, scale, segmentScale, outDir, limbIK,
 * footLock }) ->
 * { files: [[path, bytes]], characters: report entries per character (null without a rig),
 * metrics }. The rigs are exported with the user's scale on their bones (scale-rig.js), at
 * exportFps (default the capture's) over the frames plain exports take (export-frames.js); the
 * measures are taken at the solver's frames.
 */
export async function rigOutputs(
  scene,
  input,
  positions,
  targets,
  { exportFps = scene.fps, end, plants, scale, segmentScale = [], outDir, limbIK = false, footLock = true },
) {
  const files = [];
  const times = exportTimes(scene, input, { exportFps, end });
  const exported = exportVertexPositions(input, positions, times);
  const solvedEntries = [],
    naiveEntries = [];
  const characters = [],
    rigBones = [];
  for (const [c, t] of targets.entries()) {
    if (!t) {
      characters.push(null);
      solvedEntries.push(null);
      naiveEntries.push(null);
      continue;
    }
    const ch = scene.characters[c];
    const rig = scaleRig(t.rig, ch, t.targetToSource, scale[c] ?? 1, segmentScale[c] ?? {});
    const tr = rigTransfer(ch, rig, t.targetToSource, input.vertexInfo.jointToVertex[c]);
    const common = {
      frames: input.frames,
      refFrameOf: (f) => input.frameMap[f],
      vertices: input.vertices,
      floorY: input.floorY,
    };
    // the foot lock on a rig of other proportions than the capture's (the capture's own
    // skeleton as the rig reproduces the scaled copy exactly, without IK)
    const own = footLock && hasOwnProportions(input.bones.filter((b) => b.character === c));
    const motion = rigMotion(tr, {
      ...common,
      positions,
      limbIK,
      footLock: own ? footLockAt(plants, input.frameMap) : null,
    });
    const naive = rigMotion(tr, common);
    solvedEntries.push({ transfer: tr, motion });
    naiveEntries.push({ transfer: tr, motion: naive });
    const written = rigMotion(tr, {
      ...common,
      frames: times.length,
      refFrameOf: (k) => times[k],
      positions: exported,
      limbIK,
      footLock: own ? footLockAt(plants, input.frameMap, times) : null,
    });
    const fps = exportFps;
    const bvh = writeBVH(rigCharacter(rig, written, { fps, name: ch.name, animated: [tr.hips] }));
    const glb = await rigGLB(rig, written, { fps, hips: tr.hips, name: `${ch.name} on ${rig.name}` });
    files.push([path.join(outDir, `${ch.name}.bvh`), bvh], [path.join(outDir, `${ch.name}.glb`), glb]);
    // how far the rig's joints are from the solved positions (the rig keeps its own bone lengths);
    // a joint off its vertex's place (a clavicle in the chest's vertex) has no solved place
    const J = rig.joints.length,
      j2v = input.vertexInfo.jointToVertex[c];
    let worst = 0;
    for (let f = 0; f < input.frames; f++) {
      t.targetToSource.forEach((s, j) => {
        if (s < 0 || tr.anchors[j] >= 0) return;
        const o = (f * J + j) * 3,
          p = (f * input.vertices + j2v[s]) * 3;
        const d = Math.hypot(
          motion.world[o] - positions[p],
          motion.world[o + 1] - positions[p + 1],
          motion.world[o + 2] - positions[p + 2],
        );
        worst = Math.max(worst, d);
      });
    }
    // the rig's own bones as the user gets them: every mapped segment's rig joints in the motion
    const pairs = (input.lengthTargets[c]?.segments ?? []).filter((sg) => sg.pair).map((sg) => sg.pair);
    rigBones.push({ character: c, ...rigBoneErrorPct(motion.world, input.frames, rigRestPose(rig).positions, pairs) });
    characters.push({
      file: t.file,
      rig: t.rig.name,
      joints: t.rig.joints.length,
      mesh: Boolean(t.rig.mesh),
      warnings: t.rig.warnings ?? [],
      mapping: t.mapping,
      rigMaxDeviationMm: worst * 1000,
      // per capture bone: the rig joints it spans, both lengths, the ratio and the skin's radius (null: none)
      lengthTargets: (input.lengthTargets[c]?.segments ?? []).map((sg, i) => ({
        ...sg,
        skinRadiusM: input.lengthTargets[c].radii[i],
      })),
    });
  }
  const naiveOthers = naiveRetarget(input, { scale, segmentScale }); // the characters without a rig
  const resultOnRigs = rigVertexPositions(input, solvedEntries, positions, positions);
  const naiveOnRigs = rigVertexPositions(input, naiveEntries, naiveOthers, input.positions);
  const metrics = {
    // the solver's vertices against the rigs' lengths; the rigs' joints (what the user gets) for the rest
    solved: rigMeasures(input, positions, plants, { scale, segmentScale }),
    result: {
      ...rigMeasures(input, resultOnRigs, plants, { scale, segmentScale }, { bones: false }),
      mappedBoneError: rigBones,
    },
    naive: rigMeasures(input, naiveOnRigs, plants, { scale, segmentScale }, { bones: false }),
    // the capture's poses with the rigs' capsules
    reference: penetrationMaxMm(input, input.positions),
    // the input's own interaction: the capture with its own capsules (the body model at the
    // capture's size), what must not get deeper on the rigs
    capture: penetrationMaxMm(
      input,
      input.positions,
      input.bones.map((b) => b.captureRadius ?? b.radius),
    ),
  };
  return { files, characters, metrics };
}
