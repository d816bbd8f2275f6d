// The solver settings `duet retarget` takes as options, read from core/solver/settings-schema.js
// (the entries with a `cli`): the parser's spec, the --help lines and the parsed values.
import { LIST_SETTINGS, SETTINGS } from '../../core/solver/settings-schema.js';
import { numberOption } from './parse-args.js';

export const SOLVER_OPTIONS = SETTINGS.filter((s) => s.cli);
// the list settings the command takes (repeatable options; the command reads their items)
export const LIST_OPTIONS = LIST_SETTINGS.filter((s) => s.cli);

/** { name: 'v' | 'flag' | 'list' } for parseArgs. */
export function solverOptionSpec() {
  return Object.fromEntries([
    ...SOLVER_OPTIONS.map((s) => [s.cli.name, s.type === 'bool' ? 'flag' : 'v']),
    ...LIST_OPTIONS.map((s) => [s.cli.name, 'list']),
  ]);
}

const ARG = { int: ' N', number: ' F', bool: '' };

/** text in lines of at most `width` characters, each indented by `indent` spaces */
function wrap(text, indent, width) {
  const lines = [''];
  for (const word of text.split(' ')) {
    if (lines.at(-1) && lines.at(-1).length + word.length + 1 > width) lines.push('');
    lines[lines.length - 1] += (lines.at(-1) ? ' ' : '') + word;
  }
  return lines.map((l) => ' '.repeat(indent) + l).join('\n');
}

/** One --help line per option: name, argument, help, range and default. */
export function solverOptionHelp() {
  return SOLVER_OPTIONS.map((s) => {
    const arg = s.type === 'choice' ? ` ${Object.keys(s.choices).join('|')}` : ARG[s.type];
    const min = s.cli.min ?? s.min,
      max = s.cli.max ?? s.max;
    let tail = '';
    if (s.type === 'choice') tail = ` (default ${s.default})`;
    else if (s.type !== 'bool')
      tail = ` (${min} to ${max}${s.unit ? ` ${s.unit}` : ''}, default ${s.cli.defaultText ?? s.default})`;
    return `  ${`--${s.cli.name}${arg}`.padEnd(24)}${s.cli.help ?? s.help}${tail}`;
  })
    .concat(LIST_OPTIONS.map((s) => `  --${s.cli.name} ${s.cli.arg}\n${wrap(s.cli.help, 26, 92)}`))
    .join('\n');
}

/**
 * The parsed options (parseArgs' object) -> { [setting key]: value } for every solver option;
 * an option not given is the schema's default (threads: undefined, its default is the caller's).
 * Throws `--NAME must be ...` for a value out of range or not one of the words.
 */
export function solverOptionValues(o) {
  const out = {};
  for (const s of SOLVER_OPTIONS) {
    const name = s.cli.name,
      v = o[name];
    if (v === undefined) {
      out[s.key] = s.cli.callerDefault ? undefined : s.default;
    } else if (s.type === 'bool') {
      out[s.key] = !s.cli.negate;
    } else if (s.type === 'choice') {
      const words = Object.keys(s.choices);
      if (!words.includes(v)) throw new Error(`--${name} must be ${words.join(' or ')} (got '${v}')`);
      out[s.key] = v;
    } else {
      out[s.key] = numberOption(v, name, {
        min: s.cli.min ?? s.min,
        max: s.cli.max ?? s.max,
        integer: s.type === 'int',
      });
    }
  }
  return out;
}

/**
 * --weight NAME=W items -> { NAME: W } for the settings' weights (tuning); NAME is one of the
 * schema's weights (w.NAME), W within its range.
 */
export function weightOptions(items = []) {
  return Object.fromEntries(
    items.map((item) => {
      const m = /^([A-Za-z]+)=(.+)$/.exec(item);
      const entry = m && SETTINGS.find((s) => s.key === `w.${m[1]}`);
      if (!entry) {
        const names = SETTINGS.filter((s) => s.key.startsWith('w.')).map((s) => s.key.slice(2));
        throw new Error(`--weight '${item}' is not NAME=W with NAME one of ${names.join(', ')}`);
      }
      return [m[1], numberOption(m[2], 'weight', { min: entry.min, max: entry.max })];
    }),
  );
}
