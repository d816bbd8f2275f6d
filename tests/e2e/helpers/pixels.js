// Pixel checks on PNG screenshots, decoded by the browser itself (no PNG library needed):
// a blank page decodes the PNG with createImageBitmap and reads it back from an OffscreenCanvas.

async function decoderPage(browser) {
  const context = await browser.newContext();
  const page = await context.newPage();
  await page.goto('about:blank');
  return { page, context };
}

function inPageAnalysis() {
  // The returned function runs in the browser (page.evaluate ships its source), so it must be
  // self-contained: no closures over this module.
  return async ({ op, a, b, colors }) => {
    const load = async (b64) => {
      const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const bmp = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
      const cv = new OffscreenCanvas(bmp.width, bmp.height);
      const g = cv.getContext('2d', { willReadFrequently: true });
      g.drawImage(bmp, 0, 0);
      return g.getImageData(0, 0, bmp.width, bmp.height);
    };
    const A = await load(a);
    const n = A.width * A.height;
    if (op === 'diff') {
      const B = await load(b);
      if (B.width !== A.width || B.height !== A.height) return { fraction: 1, sizeMismatch: true };
      let changed = 0;
      for (let i = 0; i < 4 * n; i += 4) {
        const d = Math.max(
          Math.abs(A.data[i] - B.data[i]),
          Math.abs(A.data[i + 1] - B.data[i + 1]),
          Math.abs(A.data[i + 2] - B.data[i + 2]),
        );
        if (d > 24) changed++;
      }
      return { fraction: changed / n, changed, pixels: n };
    }
    // stats: the most common colour is the background; count what differs from it, the number
    // of distinct (quantised) colours, and pixels near each of the given hues.
    const hist = new Map();
    for (let i = 0; i < 4 * n; i += 4) {
      const key = ((A.data[i] >> 3) << 10) | ((A.data[i + 1] >> 3) << 5) | (A.data[i + 2] >> 3);
      hist.set(key, (hist.get(key) ?? 0) + 1);
    }
    let bgKey = 0,
      bgCount = -1;
    for (const [k, c] of hist)
      if (c > bgCount) {
        bgKey = k;
        bgCount = c;
      }
    const bg = [(bgKey >> 10) << 3, ((bgKey >> 5) & 31) << 3, (bgKey & 31) << 3];
    let foreground = 0;
    const near = (colors ?? []).map(() => 0);
    const hue = (r, g, bl) => {
      const mx = Math.max(r, g, bl),
        mn = Math.min(r, g, bl);
      if (mx - mn < 1e-6) return { h: 0, s: 0, v: mx };
      let h;
      if (mx === r) h = ((g - bl) / (mx - mn)) % 6;
      else if (mx === g) h = (bl - r) / (mx - mn) + 2;
      else h = (r - g) / (mx - mn) + 4;
      return { h: (h * 60 + 360) % 360, s: (mx - mn) / mx, v: mx };
    };
    const targets = (colors ?? []).map((c) =>
      hue(parseInt(c.slice(1, 3), 16), parseInt(c.slice(3, 5), 16), parseInt(c.slice(5, 7), 16)),
    );
    for (let i = 0; i < 4 * n; i += 4) {
      const r = A.data[i],
        g = A.data[i + 1],
        bl = A.data[i + 2];
      if (Math.max(Math.abs(r - bg[0]), Math.abs(g - bg[1]), Math.abs(bl - bg[2])) > 24) foreground++;
      if (targets.length) {
        const p = hue(r, g, bl);
        if (p.s > 0.35 && p.v > 60) {
          targets.forEach((t, k) => {
            const dh = Math.abs(p.h - t.h);
            if (Math.min(dh, 360 - dh) < 18) near[k]++;
          });
        }
      }
    }
    return {
      width: A.width,
      height: A.height,
      background: bg,
      distinctColors: hist.size,
      foregroundFraction: foreground / n,
      colorFractions: near.map((c) => c / n),
    };
  };
}

/** createPixelProbe(browser) -> { stats(png, { colors }), diff(pngA, pngB), close() } */
export async function createPixelProbe(browser) {
  const { page, context } = await decoderPage(browser);
  const fn = inPageAnalysis();
  const run = (arg) => page.evaluate(fn, arg);
  return {
    stats: (png, { colors = [] } = {}) => run({ op: 'stats', a: png.toString('base64'), colors }),
    diff: (a, b) => run({ op: 'diff', a: a.toString('base64'), b: b.toString('base64') }),
    close: () => context.close(),
  };
}
