// The naive retarget for the viewer (what Duet is measured against): each character scaled on
// its own, bone by bone from its root, with no interaction mesh. The same rule as the solver's
// naiveRetarget (wasm/src/solver/targets.cpp), whose measures the report calls "naive": the
// root keeps its ground position and stands as high as the legs have grown (the character's
// scale x its legs' segment scale x the mean lengthScale of its leg bones); each bone's vector
// is scaled by scale x segmentScale x lengthScale; a vertex no bone reaches is scaled about its
// character's root. tests/cross/naive-retarget.test.js holds it to the C++ one (positions equal); the
// editor's Naive view and the CLI's --target measures (bin/commands/rig-targets.js) call it.
import { SEGMENTS } from './body-model.js';

const LEGS = SEGMENTS.indexOf('legs');

/** The user's scale of a bone (targets.cpp boneScaleOf): the character's scale x its segment's. */
export function userScaleOf(bone, { scale = [], segmentScale = [] } = {}) {
  return (scale[bone.character] ?? 1) * (segmentScale[bone.character]?.[SEGMENTS[bone.segment]] ?? 1);
}

/** The solver's capsule radii at these settings (targets.cpp boneRadius: the user's scale x the input's). */
export function scaledRadii(input, settings) {
  return input.bones.map((b) => userScaleOf(b, settings) * b.radius);
}

/** naiveRetarget(input, settings { scale[], segmentScale[] }) -> Float64Array(frames * vertices * 3). */
export function naiveRetarget(input, settings = {}) {
  const { frames: F, vertices: V, positions: ref, bones, characters, floorY } = input;
  const scale = settings.scale ?? [],
    segmentScale = settings.segmentScale ?? [];
  const out = new Float64Array(ref.length);
  const done = new Uint8Array(V);
  const legFactor = characters.map((_, c) => {
    const legs = bones.filter((b) => b.character === c && b.segment === LEGS);
    return legs.length ? legs.reduce((s, b) => s + (b.lengthScale ?? 1), 0) / legs.length : 1;
  });
  const rootScale = characters.map((_, c) => (scale[c] ?? 1) * (segmentScale[c]?.legs ?? 1) * legFactor[c]);
  const k = bones.map((b) => userScaleOf(b, settings) * (b.lengthScale ?? 1));
  for (let f = 0; f < F; f++) {
    const o = f * V * 3;
    done.fill(0);
    characters.forEach((ch, c) => {
      const r = o + 3 * ch.root;
      out[r] = ref[r];
      out[r + 1] = floorY + rootScale[c] * (ref[r + 1] - floorY);
      out[r + 2] = ref[r + 2];
      done[ch.root] = 1;
    });
    bones.forEach((b, i) => {
      if (!done[b.a]) throw new Error('bones must list parents before children');
      for (let d = 0; d < 3; d++) {
        out[o + 3 * b.b + d] = out[o + 3 * b.a + d] + k[i] * (ref[o + 3 * b.b + d] - ref[o + 3 * b.a + d]);
      }
      done[b.b] = 1;
    });
    for (let v = 0; v < V; v++) {
      if (done[v]) continue;
      const c = input.vertexCharacter[v],
        r = o + 3 * characters[c].root,
        s = scale[c] ?? 1;
      for (let d = 0; d < 3; d++) out[o + 3 * v + d] = out[r + d] + s * (ref[o + 3 * v + d] - ref[r + d]);
    }
  }
  return out;
}
