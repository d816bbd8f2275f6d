// The editor document: everything an animator changes, as one immutable object. The scene's
// clips are not in it (they are the input); the document holds what is done to them:
//   { characters: [{ name, unitMeters, offset, scale, segmentScale: { spine, head, arms, legs } }],
//     settings: { method, solver: 'lg'|'gn', keyframeMethod, keyframeMode: 'count'|'gap', keyframes, maxGap,
//                 lv0, lv1, spIterations, collisions, balance, cleanFootSkate, weights: {...} },
//     edits: [{ id, character, joint, vertex, frame, target: [x,y,z], fadeIn, fadeOut, weight }],
//     pins: [{ id, a: { character, joint, vertex }, b: {...}, from, to, fadeIn, fadeOut }]: pinned contacts
//           (wasm/src/solver/terms/pin_contact_term.h), a and b held at their captured distance over from-to,
//     mappings: per character null or { rig (the target's key), joints: { [target joint]: source joint | null } }:
//               the joint-mapping entries changed by hand over the loaded mapping of that rig }
// editorReducer(doc, action) -> doc; solverSettings(doc) -> the solver's settings object.
// No React here.
import { EDIT_FADE_FRAMES, SETTINGS } from '../solver/settings-schema.js';
import { userWeights } from '../rig/solve-defaults.js';

export const SEGMENT_NAMES = ['arms', 'legs', 'spine', 'head'];

// The editor's settings are the schema's entries with a `ui` (core/solver/settings-schema.js), at
// their defaults (ui.default where the editor starts elsewhere); keyframeMode is the editor's own.
const EDITOR_SETTINGS = SETTINGS.filter((s) => s.ui);
const uiDefault = (s) => s.ui.default ?? s.default;

export const DEFAULT_WEIGHTS = Object.fromEntries(
  EDITOR_SETTINGS.filter((s) => s.key.startsWith('w.')).map((s) => [s.key.slice(2), uiDefault(s)]),
);

export const DEFAULT_SETTINGS = {
  ...Object.fromEntries(EDITOR_SETTINGS.filter((s) => !s.key.startsWith('w.')).map((s) => [s.key, uiDefault(s)])),
  keyframeMode: 'gap',
  weights: DEFAULT_WEIGHTS,
};

// The settings that take one of a few words; a share with another value gets the default.
const SETTING_CHOICES = {
  ...Object.fromEntries(EDITOR_SETTINGS.filter((s) => s.type === 'choice').map((s) => [s.key, Object.keys(s.choices)])),
  keyframeMode: ['count', 'gap'],
};

const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
const finite = (v, fallback) => (typeof v === 'number' && Number.isFinite(v) ? v : fallback);

/** The document a scene opens with; `scales` (one per character, e.g. the demo's) start the uniform scales. */
export function initialDocument(scene, projectId = 0, { scales = null } = {}) {
  return {
    projectId,
    characters: scene.characters.map((c, i) => ({
      name: c.name,
      unitMeters: c.unitMeters,
      offset: 0,
      scale: clamp(finite(scales?.[i], 1), 0.5, 1.5),
      segmentScale: { arms: 1, legs: 1, spine: 1, head: 1 },
    })),
    settings: DEFAULT_SETTINGS,
    edits: [],
    pins: [],
    mappings: scene.characters.map(() => null),
  };
}

let nextEditId = 1;
let nextPinId = 1;

function setCharacter(doc, index, patch) {
  return { ...doc, characters: doc.characters.map((c, i) => (i === index ? { ...c, ...patch } : c)) };
}

function setMapping(doc, index, mapping) {
  const mappings = doc.characters.map((_, i) => (i === index ? mapping : (doc.mappings?.[i] ?? null)));
  return { ...doc, mappings };
}

export function editorReducer(doc, action) {
  switch (action.type) {
    case 'rename':
      return setCharacter(doc, action.index, { name: String(action.name) });
    case 'units':
      return setCharacter(doc, action.index, { unitMeters: Number(action.unitMeters) });
    case 'offset':
      return setCharacter(doc, action.index, { offset: Math.round(Number(action.offset) || 0) });
    case 'scale':
      return setCharacter(doc, action.index, { scale: clamp(Number(action.scale), 0.5, 1.5) });
    case 'segmentScale': {
      const c = doc.characters[action.index];
      return setCharacter(doc, action.index, {
        segmentScale: { ...c.segmentScale, [action.segment]: clamp(Number(action.value), 0.5, 1.5) },
      });
    }
    case 'settings':
      return { ...doc, settings: { ...doc.settings, ...action.patch } };
    case 'weight':
      return {
        ...doc,
        settings: {
          ...doc.settings,
          weights: { ...doc.settings.weights, [action.name]: Math.max(0, Number(action.value) || 0) },
        },
      };
    case 'resetWeights':
      return { ...doc, settings: { ...doc.settings, weights: DEFAULT_WEIGHTS } };
    case 'addEdit': {
      const edit = {
        fadeIn: EDIT_FADE_FRAMES,
        fadeOut: EDIT_FADE_FRAMES,
        weight: 0,
        ...action.edit,
        id: action.edit.id ?? nextEditId++,
      };
      nextEditId = Math.max(nextEditId, edit.id + 1);
      return { ...doc, edits: [...doc.edits, edit] };
    }
    case 'updateEdit':
      return { ...doc, edits: doc.edits.map((e) => (e.id === action.id ? { ...e, ...action.patch } : e)) };
    case 'removeEdit':
      return { ...doc, edits: doc.edits.filter((e) => e.id !== action.id) };
    case 'addPin': {
      const pin = {
        fadeIn: EDIT_FADE_FRAMES,
        fadeOut: EDIT_FADE_FRAMES,
        ...action.pin,
        id: action.pin.id ?? nextPinId++,
      };
      nextPinId = Math.max(nextPinId, pin.id + 1);
      return { ...doc, pins: [...(doc.pins ?? []), pin] };
    }
    case 'updatePin':
      return { ...doc, pins: (doc.pins ?? []).map((p) => (p.id === action.id ? { ...p, ...action.patch } : p)) };
    case 'removePin':
      return { ...doc, pins: (doc.pins ?? []).filter((p) => p.id !== action.id) };
    case 'mapJoint': {
      // { character, rig, joint, source }: a mapping entry by hand (another rig starts afresh)
      const old = doc.mappings?.[action.character];
      const joints = old && old.rig === action.rig ? old.joints : {};
      const entry = { [action.joint]: action.source ?? null };
      return setMapping(doc, action.character, { rig: action.rig, joints: { ...joints, ...entry } });
    }
    case 'resetMapping':
      return setMapping(doc, action.character, null);
    default:
      throw new Error(`unknown editor action ${action.type}`);
  }
}

/** The solver's settings object (core/solver/solver-input.js settingsText) for a document. */
export function solverSettings(doc) {
  const s = doc.settings;
  const byCount = s.keyframeMode === 'count';
  return {
    method: s.method,
    solver: s.solver,
    scale: doc.characters.map((c) => c.scale),
    segmentScale: doc.characters.map((c) => ({ ...c.segmentScale })),
    spIterations: s.spIterations,
    lv0: s.lv0,
    lv1: s.lv1,
    keyframeMethod: s.keyframeMethod,
    keyframes: byCount ? s.keyframes : undefined,
    maxGap: byCount ? 1000000 : s.maxGap,
    collisions: s.collisions,
    balance: s.balance,
    cleanFootSkate: s.cleanFootSkate,
    // only the weights the user changed: the rest are the engine's defaults, or on a rig scene
    // the rig's (core/rig/solve-defaults.js solveSettings, which the session applies)
    weights: userWeights(s.weights),
    edits: doc.edits.map((e) => ({
      vertex: e.vertex,
      frame: e.frame,
      target: e.target,
      fadeIn: e.fadeIn,
      fadeOut: e.fadeOut,
      weight: e.weight || 0,
    })),
    pins: (doc.pins ?? []).map((p) => ({
      a: p.a.vertex,
      b: p.b.vertex,
      from: Math.min(p.from, p.to),
      to: Math.max(p.from, p.to),
      fadeIn: p.fadeIn,
      fadeOut: p.fadeOut,
    })),
  };
}

/** The part of the document that changes the scene geometry (needs a new preprocess). */
export function sceneKey(doc) {
  return doc.characters.map((c) => `${c.unitMeters}@${c.offset}`).join('|');
}

/** What a share stores of the document's characters (everything the document holds per character). */
export function sharedCharacters(doc) {
  return doc.characters.map(({ name, unitMeters, offset, scale, segmentScale }) => ({
    name,
    unitMeters,
    offset,
    scale,
    segmentScale: { ...segmentScale },
  }));
}

/**
 * documentFromShare(scene (from the clips), { characters, settings, edits }, projectId) -> doc.
 * Starts from initialDocument and takes the share's values where they are valid, so an old or
 * partial share still opens. Throws when the share names a different number of characters.
 */
export function documentFromShare(scene, shared, projectId = 0) {
  const doc = initialDocument(scene, projectId);
  const chars = Array.isArray(shared?.characters) ? shared.characters : [];
  if (chars.length && chars.length !== doc.characters.length) {
    throw new Error(`the share names ${chars.length} characters, its clips hold ${doc.characters.length}`);
  }
  const characters = doc.characters.map((c, i) => {
    const s = chars[i];
    if (!s) return c;
    const seg = s.segmentScale ?? {};
    return {
      name: typeof s.name === 'string' && s.name ? s.name : c.name,
      unitMeters: finite(s.unitMeters, 0) > 0 ? s.unitMeters : c.unitMeters,
      offset: Math.round(finite(s.offset, 0)),
      scale: clamp(finite(s.scale, 1), 0.5, 1.5),
      segmentScale: Object.fromEntries(SEGMENT_NAMES.map((k) => [k, clamp(finite(seg[k], 1), 0.5, 1.5)])),
    };
  });
  const st = shared?.settings && typeof shared.settings === 'object' ? shared.settings : {};
  const settings = { ...DEFAULT_SETTINGS };
  for (const k of Object.keys(DEFAULT_SETTINGS)) {
    if (k !== 'weights' && typeof st[k] === typeof DEFAULT_SETTINGS[k]) settings[k] = st[k];
  }
  for (const [k, allowed] of Object.entries(SETTING_CHOICES))
    if (!allowed.includes(settings[k])) settings[k] = DEFAULT_SETTINGS[k];
  settings.weights = { ...DEFAULT_WEIGHTS };
  for (const k of Object.keys(DEFAULT_WEIGHTS))
    settings.weights[k] = Math.max(0, finite(st.weights?.[k], DEFAULT_WEIGHTS[k]));
  const edits = (Array.isArray(shared?.edits) ? shared.edits : [])
    .filter(
      (e) =>
        e &&
        Number.isInteger(e.vertex) &&
        Number.isInteger(e.frame) &&
        Array.isArray(e.target) &&
        e.target.length === 3,
    )
    .map((e, i) => ({
      fadeIn: EDIT_FADE_FRAMES,
      fadeOut: EDIT_FADE_FRAMES,
      weight: 0,
      ...e,
      id: Number.isFinite(e.id) ? e.id : i + 1,
      target: e.target.map(Number),
    }));
  for (const e of edits) nextEditId = Math.max(nextEditId, e.id + 1);
  const pins = sharedPins(shared?.pins);
  for (const p of pins) nextPinId = Math.max(nextPinId, p.id + 1);
  return { projectId, characters, settings, edits, pins };
}

const pinEnd = (e) =>
  e && Number.isInteger(e.character) && Number.isInteger(e.joint) && Number.isInteger(e.vertex) && e.vertex >= 0;

/** A share's pins that name two joints and a frame range (fades at the default where they are not numbers). */
function sharedPins(pins) {
  return (Array.isArray(pins) ? pins : [])
    .filter((p) => p && pinEnd(p.a) && pinEnd(p.b) && p.a.vertex !== p.b.vertex)
    .filter((p) => Number.isInteger(p.from) && Number.isInteger(p.to) && p.from >= 0 && p.to >= 0)
    .map((p, i) => ({
      id: Number.isFinite(p.id) ? p.id : i + 1,
      a: { character: p.a.character, joint: p.a.joint, vertex: p.a.vertex },
      b: { character: p.b.character, joint: p.b.joint, vertex: p.b.vertex },
      from: Math.min(p.from, p.to),
      to: Math.max(p.from, p.to),
      fadeIn: Math.max(0, Math.round(finite(p.fadeIn, EDIT_FADE_FRAMES))),
      fadeOut: Math.max(0, Math.round(finite(p.fadeOut, EDIT_FADE_FRAMES))),
    }));
}
