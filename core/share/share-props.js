// Props in a share (issue 18): a share's scene carries its props as plain JSON beside the clips
// (scene.props; a prop is small: its box and one pose per frame), so opening the link rebuilds
// them without another upload. sharedProps -> JSON, propsFromShare -> Props (checked: a share is
// someone else's document).

const POSE_DIGITS = 1e6; // micrometres and micro-units of rotation: far below what the viewer shows

/** Props (core/scene/prop.js) -> the JSON a share's scene holds. */
export function sharedProps(props = []) {
  return props.map((p) => ({
    name: p.name,
    file: p.source?.file ?? p.name,
    format: p.source?.format ?? 'glb',
    kind: p.kind,
    scaleWith: p.scaleWith ?? null,
    box: { min: [...p.box.min], max: [...p.box.max] },
    frameTime: p.frameTime,
    frameCount: p.frameCount,
    pose: Array.from(p.pose, (v) => Math.round(v * POSE_DIGITS) / POSE_DIGITS),
    // a mesh prop's sample points and hull (core/scene/prop-shape.js), as read: the solve's points
    ...(p.samples ? { samples: Array.from(p.samples), hull: Array.from(p.hull ?? []) } : {}),
  }));
}

const finite = (v) => typeof v === 'number' && Number.isFinite(v);
const vec3 = (v) => Array.isArray(v) && v.length === 3 && v.every(finite);

/** A share's scene.props -> Props; throws an Error naming the prop and what is wrong with it. */
export function propsFromShare(list, characterCount) {
  if (list === undefined || list === null) return [];
  if (!Array.isArray(list)) throw new Error('share: its props are not a list');
  return list.map((p, i) => {
    const bad = (why) => new Error(`share: prop ${i + 1} ${why}`);
    if (!p || typeof p !== 'object' || typeof p.name !== 'string') throw bad('has no name');
    if (!['moving', 'fixed'].includes(p.kind)) throw bad(`has kind '${p.kind}' (moving or fixed)`);
    if (p.scaleWith !== null && !(Number.isInteger(p.scaleWith) && p.scaleWith >= 0 && p.scaleWith < characterCount)) {
      throw bad('scales with a character the scene does not have');
    }
    if (!p.box || !vec3(p.box.min) || !vec3(p.box.max) || p.box.min.some((v, k) => !(v < p.box.max[k])))
      throw bad('has no box');
    if (!(Number.isInteger(p.frameCount) && p.frameCount >= 1) || !(finite(p.frameTime) && p.frameTime > 0))
      throw bad('has no frames');
    if (!Array.isArray(p.pose) || p.pose.length !== 12 * p.frameCount || !p.pose.every(finite))
      throw bad('has a broken motion');
    const shape = p.samples === undefined ? {} : sharedShape(p, bad);
    return {
      name: p.name,
      source: { file: String(p.file ?? p.name), format: String(p.format ?? 'glb') },
      kind: p.kind,
      scaleWith: p.scaleWith,
      box: { min: [...p.box.min], max: [...p.box.max] },
      frameTime: p.frameTime,
      frameCount: p.frameCount,
      pose: Float64Array.from(p.pose),
      ...shape,
    };
  });
}

const MAX_SAMPLES = 4096; // the solver's limit on a prop's points (api/solver_codec.cpp)

function sharedShape(p, bad) {
  const { samples, hull } = p;
  if (!Array.isArray(samples) || samples.length % 3 || samples.length < 24 || samples.length > 3 * MAX_SAMPLES)
    throw bad('has broken sample points');
  if (!samples.every(finite)) throw bad('has broken sample points');
  if (!Array.isArray(hull) || hull.length % 4 || hull.length > 4 * MAX_SAMPLES || !hull.every(finite))
    throw bad('has a broken hull');
  return { samples: Float64Array.from(samples), hull: Float64Array.from(hull) };
}
