// The rig weights (core/rig/solve-defaults.js) reach the engine the same way from the CLI and
// from the editor: for a scene whose performers are on users' rigs, the weights in the settings
// text `duet retarget --target` sends equal those the editor's session sends for its document
// (untouched, and with one weight changed by the user), and a scene without rigs gets none.
import test from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { cmuTakes, repoRoot } from '../data-dir.js';
import { loadScene, parseRetargetArgs, retargetSettings } from '../../bin/commands/retarget.js';
import { parseTargets } from '../../bin/commands/rig-targets.js';
import { buildSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { createRetargetSession } from '../../core/solver/retarget-session.js';
import { editorReducer, initialDocument, solverSettings } from '../../core/editor/document.js';
import { RIG_ITERATIONS, RIG_WEIGHTS } from '../../core/rig/solve-defaults.js';

const [A, B] = cmuTakes()[0];
const rig = (n) => path.join(repoRoot, 'tests/fixtures/rigs', `${n}.glb`);
const TARGETS = [`0=${rig('mixamo')}`, `1=${rig('rigify')}`];

/** The w.* lines of a settings text, as a name -> value object. */
const weightLines = (text) =>
  Object.fromEntries(
    text
      .split('\n')
      .filter((l) => l.startsWith('w.'))
      .map((l) => l.slice(2).split('=')),
  );

/** The value of one key=value line of a settings text (undefined: absent). */
const settingLine = (text, key) =>
  text
    .split('\n')
    .find((l) => l.startsWith(`${key}=`))
    ?.slice(key.length + 1);

/** The settings text the CLI sends for these options. */
async function cliText(extra, { rigs }) {
  const o = parseRetargetArgs([
    A,
    B,
    '--out',
    '/nonexistent',
    ...(rigs ? TARGETS.flatMap((t) => ['--target', t]) : []),
    ...extra,
  ]);
  const scene = await loadScene(o._);
  const targets = await parseTargets(o.target, o.map, scene);
  const input = buildSolverInput(scene, { fps: 30, end: 40, targets });
  const settings = retargetSettings(o, input, { scale: [1, 1], segmentScale: [{}, {}], threads: 1 });
  return settingsText(settings);
}

/** The settings text the editor's session sends for the document (after these actions). */
async function editorText(actions, { rigs }) {
  const scene = await loadScene([A, B]);
  const targets = rigs ? await parseTargets(TARGETS, [], scene) : [];
  const input = buildSolverInput(scene, { fps: 30, end: 40, targets });
  const sent = [];
  const client = {
    onSolveEvent() {},
    request(type, payload) {
      sent.push({ type, payload });
      return Promise.resolve({});
    },
  };
  const session = createRetargetSession(client);
  await session.setScene(scene, { input });
  const doc = actions.reduce(editorReducer, initialDocument(scene));
  session.solve(solverSettings(doc), { threads: 1 });
  return sent.find((m) => m.type === 'solve').payload.settings;
}

test("a rig scene: the editor sends the CLI's weights (the rig defaults)", async () => {
  const cliSent = await cliText([], { rigs: true });
  const editorSent = await editorText([], { rigs: true });
  const cli = weightLines(cliSent);
  assert.deepEqual(weightLines(editorSent), cli);
  assert.equal(Number(cli.contact), RIG_WEIGHTS.contact);
  assert.equal(Number(cli.acceleration), RIG_WEIGHTS.acceleration);
  // collision is not sent: the engine's own default (solve-defaults.js: 100 pressed Rigify's spine)
  assert.equal(cli.collision, undefined);
  assert.equal(Number(settingLine(cliSent, 'lv1')), RIG_ITERATIONS.lv1);
  assert.equal(settingLine(editorSent, 'lv1'), settingLine(cliSent, 'lv1'));
  // the separation pass (issue #11's overlap bar) runs in the editor's rig solves as in the CLI's
  assert.equal(Number(settingLine(cliSent, 'separationIterations')), RIG_ITERATIONS.separationIterations);
  assert.equal(settingLine(editorSent, 'separationIterations'), settingLine(cliSent, 'separationIterations'));
});

test("a rig scene with Lv1 iterations the user set: both send the user's", async () => {
  const cliSent = await cliText(['--lv1', '7'], { rigs: true });
  const editorSent = await editorText([{ type: 'settings', patch: { lv1: 7 } }], { rigs: true });
  assert.equal(settingLine(cliSent, 'lv1'), '7');
  assert.equal(settingLine(editorSent, 'lv1'), '7');
});

test("a rig scene with a weight the user set: both send the user's over the rig's", async () => {
  const cli = weightLines(await cliText(['--weight', 'contact=500'], { rigs: true }));
  const editor = weightLines(await editorText([{ type: 'weight', name: 'contact', value: 500 }], { rigs: true }));
  assert.deepEqual(editor, cli);
  assert.equal(Number(cli.contact), 500);
  assert.equal(Number(cli.acceleration), RIG_WEIGHTS.acceleration);
});

test('a scene without rigs: neither sends a weight (the engine defaults)', async () => {
  assert.deepEqual(weightLines(await cliText([], { rigs: false })), {});
  assert.deepEqual(weightLines(await editorText([], { rigs: false })), {});
});
