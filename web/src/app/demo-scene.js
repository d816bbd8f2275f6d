// Loads the demo scene: /demo/scene.json lists BVH files (relative to it); each is parsed into
// a Character and the lot becomes one Scene. No React here.
import { parseBVH } from '../../../core/formats/bvh.js';
import { makeScene } from '../../../core/scene/scene.js';

export const DEMO_SCENE_URL = '/demo/scene.json';
export { DEMO_SCALES } from '../../../core/demo/demo-defaults.js'; // the scales the demo opens with

async function fetchOk(url, kind, signal) {
  const res = await fetch(url, { signal });
  if (!res.ok) throw new Error(`could not load ${kind} ${url} (HTTP ${res.status})`);
  return res;
}

/**
 * A scene.json `files` entry may be a path string or { file | url | path, name }; the
 * optional `characters` list names them in the same order (strings or { name }).
 */
function entryOf(item, character) {
  const named = typeof character === 'string' ? character : character?.name;
  if (typeof item === 'string') return { path: item, name: named };
  return { path: item.file ?? item.url ?? item.path, name: item.name ?? named };
}

/**
 * loadSceneManifest(url) -> { scene, manifest, files: [{ name, bytes }] }. The manifest is the parsed scene.json; its
 * other fields (name, fps, ...) are passed through for the UI.
 */
export async function loadSceneManifest(url = DEMO_SCENE_URL, { signal } = {}) {
  const manifestUrl = new URL(url, window.location.href);
  const manifest = await (await fetchOk(manifestUrl, 'scene', signal)).json();
  const files = Array.isArray(manifest.files) ? manifest.files : [];
  if (!files.length) throw new Error(`${url} lists no files`);
  const names = Array.isArray(manifest.characters) ? manifest.characters : [];
  const sourceFiles = [];
  const characters = await Promise.all(
    files.map(async (item, i) => {
      const { path, name } = entryOf(item, names[i]);
      const fileUrl = new URL(path, manifestUrl);
      const text = await (await fetchOk(fileUrl, 'clip', signal)).text();
      const file = fileUrl.pathname.replace(/^.*\//, '');
      // in the characters' order (shares rely on it)
      sourceFiles[i] = { name: file, bytes: new TextEncoder().encode(text) };
      return parseBVH(text, name ? { file, name } : { file });
    }),
  );
  const scene = makeScene(characters, manifest.fps ? { fps: manifest.fps } : {});
  return { scene, manifest, files: sourceFiles };
}
