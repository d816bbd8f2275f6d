// One settings schema (core/solver/settings-schema.js): the engine's defaults, parser and report
// echo are generated from it at build time, the JS settings text is written from it. Here the
// native engine solves a short scene and its report's `settings` echo is compared with the schema:
// with no settings (the C++ defaults), and with every setting set away from its default through
// settingsText (the JS writer and the C++ parser agree on every key and value).
import test from 'node:test';
import assert from 'node:assert/strict';
import { cmuTakes } from '../data-dir.js';
import { loadScene, runNativeEngine } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { SETTINGS, defaultSettings, readSetting } from '../../core/solver/settings-schema.js';

const [A, B] = cmuTakes()[0];
let bytes;

async function sceneBytes() {
  if (bytes) return bytes;
  const full = buildSolverInput(await loadScene([A, B]), { fps: 30 });
  bytes = encodeSolverInput({ ...full, frames: 12, positions: full.positions.slice(0, 12 * full.vertices * 3) });
  return bytes;
}

// A value of each setting other than its default, inside its range.
function changed(s) {
  if (s.type === 'bool') return !s.default;
  if (s.type === 'choice') return Object.keys(s.choices).find((w) => w !== s.default);
  if (s.type === 'number') return s.default + 0.5 <= s.max ? s.default + 0.5 : s.min;
  return s.default === s.min ? s.min + 2 : s.min;
}

test('the engine with no settings echoes the schema defaults (C++ defaults == schema)', async () => {
  const { report } = await runNativeEngine(await sceneBytes(), '', { quiet: true });
  assert.deepEqual(
    Object.keys(report.settings),
    SETTINGS.map((s) => s.key),
    'one echo per schema setting, in order',
  );
  for (const s of SETTINGS) assert.equal(report.settings[s.key], s.default, s.key);
  for (const s of SETTINGS.filter((x) => x.key.startsWith('w.')))
    assert.equal(report.weights[s.key.slice(2)], s.default, s.key);
});

test('settingsText of the schema defaults is read back as them', async () => {
  const text = settingsText(defaultSettings());
  assert.equal(text.trim().split('\n').length, SETTINGS.length, text);
  const { report } = await runNativeEngine(await sceneBytes(), text, { quiet: true });
  for (const s of SETTINGS) assert.equal(report.settings[s.key], readSetting(defaultSettings(), s), s.key);
});

test('every setting away from its default crosses settingsText -> the C++ parser -> the echo', async () => {
  const settings = defaultSettings();
  for (const s of SETTINGS) {
    const path = (s.js ?? s.key).split('.');
    const o = path.length > 1 ? settings[path[0]] : settings;
    o[path.at(-1)] = changed(s);
  }
  // (the iteration counts go to 0: the values are what is checked, not the solve)
  const { report } = await runNativeEngine(await sceneBytes(), settingsText(settings), { quiet: true });
  for (const s of SETTINGS) {
    const want = readSetting(settings, s);
    assert.notEqual(want, s.default, s.key);
    assert.equal(report.settings[s.key], want, s.key);
  }
});

test('a value out of the schema range is refused by both sides with the setting named', async () => {
  const lv0 = SETTINGS.find((s) => s.key === 'lv0');
  assert.throws(() => settingsText({ lv0: lv0.max + 1 }), /setting 'lv0' must be a whole number from 0 to 1000/);
  await assert.rejects(
    runNativeEngine(await sceneBytes(), `lv0=${lv0.max + 1}\n`, { quiet: true }),
    /setting 'lv0' must be a whole number from 0 to 1000/,
  );
});
