// The settings schema (core/solver/settings-schema.js) is well formed, and the JS that reads it
// (the CLI's options and --help, the editor's defaults, settingsText) says what it says. The
// engine's side: tests/cross/settings-schema.test.js.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { EDIT_FADE_FRAMES, SETTINGS, defaultSettings } from '../solver/settings-schema.js';
import { settingsText } from '../solver/solver-input.js';
import { DEFAULT_SETTINGS, DEFAULT_WEIGHTS, editorReducer } from '../editor/document.js';
import { solverOptionHelp, solverOptionValues } from '../../bin/commands/solver-options.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

test('every setting has a key, a type, a default inside its range or words, a C++ field and help', () => {
  const keys = new Set();
  for (const s of SETTINGS) {
    assert.ok(!keys.has(s.key), `${s.key} declared twice`);
    keys.add(s.key);
    assert.ok(['int', 'number', 'bool', 'choice'].includes(s.type), s.key);
    assert.ok(typeof s.help === 'string' && s.help.length > 5, `${s.key} help`);
    assert.ok(typeof s.cpp === 'string' || typeof s.cpp?.field === 'string', `${s.key} cpp`);
    if (s.type === 'int' || s.type === 'number') {
      assert.ok(s.min <= s.default && s.default <= s.max, `${s.key}: ${s.min} <= ${s.default} <= ${s.max}`);
      if (s.type === 'int')
        assert.ok(Number.isInteger(s.default) && Number.isInteger(s.min) && Number.isInteger(s.max), s.key);
    }
    if (s.type === 'choice') {
      assert.ok(s.default in s.choices, s.key);
      assert.deepEqual(Object.keys(s.cpp.enum), Object.keys(s.choices), `${s.key}: a C++ value per word`);
    }
    if (s.type === 'bool') assert.equal(typeof s.default, 'boolean', s.key);
  }
});

test('duet retarget --help lists every CLI setting with its default, from the schema', () => {
  const r = spawnSync(process.execPath, [path.join(root, 'bin/duet.js'), 'retarget', '--help'], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const help = solverOptionHelp();
  assert.ok(r.stdout.includes(help), 'the generated lines are in --help');
  for (const s of SETTINGS.filter((x) => x.cli)) {
    const line = r.stdout.split('\n').find((l) => l.startsWith(`  --${s.cli.name} `));
    assert.ok(line, `--${s.cli.name} in --help`);
    if (s.type !== 'bool')
      assert.match(
        line,
        new RegExp(`default ${String(s.cli.defaultText ?? s.default).replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}`),
        line,
      );
  }
});

test('the CLI parses its options by the schema: defaults, ranges, words, flags', () => {
  const none = solverOptionValues({});
  for (const s of SETTINGS.filter((x) => x.cli))
    assert.equal(none[s.key], s.cli.callerDefault ? undefined : s.default, s.key);
  const some = solverOptionValues({ lv0: '3', solver: 'gn', 'no-collisions': true, balance: true, morph: '0.25' });
  assert.deepEqual(
    [some.lv0, some.solver, some.collisions, some.balance, some.morphFraction],
    [3, 'gn', false, true, 0.25],
  );
  assert.throws(
    () => solverOptionValues({ lv0: '1001' }),
    /--lv0 must be a whole number from 0 to 1000 \(got '1001'\)/,
  );
  assert.throws(() => solverOptionValues({ lv1: '2.5' }), /--lv1 must be a whole number/);
  assert.throws(() => solverOptionValues({ method: 'fast' }), /--method must be mr or sp \(got 'fast'\)/);
  assert.throws(() => solverOptionValues({ keyframes: '1' }), /--keyframes must be a whole number from 2/);
});

test('the editor starts from the schema: its settings and weights are the entries with a ui', () => {
  for (const s of SETTINGS.filter((x) => x.ui)) {
    const value = s.key.startsWith('w.') ? DEFAULT_WEIGHTS[s.key.slice(2)] : DEFAULT_SETTINGS[s.key];
    assert.equal(value, s.ui.default ?? s.default, s.key);
  }
  assert.equal(DEFAULT_SETTINGS.keyframes, 20, 'the editor counts from 20 keyframes (ui.default)');
  assert.ok(!('ground' in DEFAULT_WEIGHTS), 'a weight without ui is not an editor control');
  const doc = editorReducer(
    { edits: [] },
    { type: 'addEdit', edit: { id: 1, vertex: 0, frame: 3, target: [0, 0, 0] } },
  );
  assert.deepEqual([doc.edits[0].fadeIn, doc.edits[0].fadeOut], [EDIT_FADE_FRAMES, EDIT_FADE_FRAMES]);
});

test('settingsText writes each scalar setting once by its schema key, booleans as 0/1, and refuses bad values', () => {
  const text = settingsText({ ...defaultSettings(), edits: [{ vertex: 1, frame: 2, target: [0, 1, 2] }] });
  const lines = text.trim().split('\n');
  assert.deepEqual(
    lines.slice(0, SETTINGS.length).map((l) => l.split('=')[0]),
    SETTINGS.map((s) => s.key),
  );
  assert.ok(lines.includes('collisions=1') && lines.includes('balance=0') && lines.includes('w.bone=4'), text);
  assert.equal(lines.at(-1), `edit=1,2,0,1,2,${EDIT_FADE_FRAMES},${EDIT_FADE_FRAMES},0`);
  assert.equal(settingsText({ lv0: 3 }), 'lv0=3\n', 'a value left out is the engine default: not written');
  assert.throws(() => settingsText({ method: 'fast' }), /setting 'method' must be mr or sp/);
  assert.throws(() => settingsText({ weights: { bone: -1 } }), /setting 'w.bone' must be a number from 0/);
});
