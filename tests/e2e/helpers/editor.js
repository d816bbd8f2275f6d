// The editor page as the end-to-end tests open it: the real server, Chromium, the page at `url`
// with its scene ready; then the waits and readers several test files need.
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { startServer } from './server.js';
import { launchBrowser, openPage } from './browser.js';
import { createPixelProbe } from './pixels.js';
import { parseBVH } from '../../../core/formats/bvh.js';

/** -> { server, browser, probe (null unless `pixels`), page, errors, close() } */
export async function openEditor({ pixels = false, url = '/', env } = {}) {
  const server = await startServer(env ? { env } : undefined);
  const browser = await launchBrowser();
  const probe = pixels ? await createPixelProbe(browser) : null;
  const { page, errors } = await openPage(browser, `${server.url}${url}`);
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  return { server, browser, probe, page, errors };
}

/** Closes what openEditor started (either may be missing when it failed half way). */
export async function closeEditor(editor) {
  await editor?.browser?.close();
  await editor?.server?.stop();
}

/** Waits until the solve is done and the measures are the finished run's. */
export function waitSolved(page, timeout, polling = 50) {
  return page.waitForFunction(
    () =>
      document.querySelector('.app')?.dataset.solvePhase === 'done' &&
      document.querySelector('[data-testid="measures"]')?.dataset.stale === 'false',
    null,
    { timeout, polling },
  );
}

/** Clicks a button and collects `n` downloads (rejects after timeoutMs). */
export async function downloadsOf(page, button, n, timeoutMs = 60_000) {
  const downloads = [];
  const got = new Promise((resolve) => {
    page.on('download', (d) => {
      downloads.push(d);
      if (downloads.length === n) resolve();
    });
  });
  await page.getByRole('button', { name: button }).click();
  let timer;
  const late = new Promise((_, rej) => {
    timer = setTimeout(() => rej(new Error(`only ${downloads.length} downloads`)), timeoutMs);
  });
  try {
    await Promise.race([got, late]);
  } finally {
    clearTimeout(timer); // a pending timer would keep the test file's process alive that long
    page.removeAllListeners('download');
  }
  return downloads;
}

/** A downloaded GLB (a Buffer) read by three's GLTFLoader. */
export const parseGLB = (buf) =>
  new Promise((resolve, reject) => {
    const ab = buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);
    new GLTFLoader().parse(ab, '', resolve, reject);
  });

/** The demo's characters as the page reads them (demo-scene.js: its manifest, then parseBVH each file). */
export async function demoCharacters(serverUrl) {
  const manifest = await (await fetch(`${serverUrl}/demo/scene.json`)).json();
  return Promise.all(
    manifest.files.map(async (f, i) =>
      parseBVH(await (await fetch(`${serverUrl}/demo/${f}`)).text(), { file: f, name: manifest.characters[i] }),
    ),
  );
}

/**
 * Records every size the view's canvas takes from now on; the returned function reads them
 * ("WxH" strings, the size at the call first).
 */
export async function recordCanvasSizes(page) {
  await page.evaluate(() => {
    const c = document.querySelector('canvas.viewport-canvas');
    const sizes = new Set([`${c.clientWidth}x${c.clientHeight}`]);
    new ResizeObserver(() => sizes.add(`${c.clientWidth}x${c.clientHeight}`)).observe(c);
    window.duetCanvasSizes = sizes;
  });
  return () => page.evaluate(() => [...window.duetCanvasSizes]);
}
