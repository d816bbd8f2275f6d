// duet retarget --pin A:JOINT,B:JOINT,FROM-TO[,FADE] (the schema's list setting `pin`,
// core/solver/settings-schema.js): each item -> the solver's pin { a, b, from, to, fadeIn, fadeOut } on the
// scene's vertices, every error naming the item.
import { EDIT_FADE_FRAMES } from '../../core/solver/settings-schema.js';
import { characterIndex } from './rig-targets.js';

const FORM = 'A:JOINT,B:JOINT,FROM-TO[,FADE]';

function pinEnd(text, item, scene, input) {
  const m = /^([^:]+):(.+)$/.exec(text ?? '');
  if (!m) throw new Error(`--pin '${item}' is not ${FORM}`);
  const c = characterIndex(m[1], scene.characters, '--pin');
  const joints = scene.characters[c].joints;
  const j = joints.findIndex((jt) => jt.name === m[2]);
  if (j < 0) throw new Error(`--pin: ${scene.characters[c].name} has no joint '${m[2]}'`);
  return input.vertexInfo.jointToVertex[c][j];
}

/** The --pin items -> the settings' pins; FROM-TO are solver frames (0 .. input.frames - 1). */
export function parsePins(items = [], scene, input) {
  return items.map((item) => {
    const [a, b, range, fade, ...rest] = item.split(',');
    const r = /^(\d+)-(\d+)$/.exec(range ?? '');
    if (!r || rest.length || (fade !== undefined && !/^\d+$/.test(fade)))
      throw new Error(`--pin '${item}' is not ${FORM}`);
    const from = Number(r[1]),
      to = Number(r[2]);
    if (from > to || to >= input.frames)
      throw new Error(`--pin '${item}': frames ${from}-${to} are not within 0-${input.frames - 1}`);
    const pin = { a: pinEnd(a, item, scene, input), b: pinEnd(b, item, scene, input), from, to };
    if (pin.a === pin.b) throw new Error(`--pin '${item}' names one joint twice`);
    const f = fade === undefined ? EDIT_FADE_FRAMES : Number(fade);
    return { ...pin, fadeIn: f, fadeOut: f };
  });
}
