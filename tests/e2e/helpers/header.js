// The header at the widths issue #17 names: its height and the pitch's line count at each, with a
// screenshot of the header per width (tests/artifacts/header-<label>-<width>.png). The viewport
// is restored afterwards.
import { saveArtifact } from './artifacts.js';

export const HEADER_WIDTHS = [
  [1280, 800],
  [1366, 768],
  [1920, 1080],
  [390, 844],
];

/** headerAt(page, label) -> [{ width, headerPx, pitchLines, overflowPx }] at each HEADER_WIDTHS entry. */
export async function headerAt(page, label) {
  const before = page.viewportSize();
  const rows = [];
  for (const [width, height] of HEADER_WIDTHS) {
    await page.setViewportSize({ width, height });
    await page.waitForTimeout(150); // layout and the viewer's resize
    const row = await page.evaluate(() => {
      const header = document.querySelector('.topbar');
      const pitch = document.querySelector('[data-testid="pitch"]');
      const lineHeight =
        parseFloat(getComputedStyle(pitch).lineHeight) || 1.2 * parseFloat(getComputedStyle(pitch).fontSize);
      return {
        headerPx: Math.round(header.getBoundingClientRect().height),
        pitchLines: Math.round(pitch.getBoundingClientRect().height / lineHeight),
        overflowPx: Math.max(0, document.documentElement.scrollWidth - window.innerWidth),
      };
    });
    rows.push({ width, ...row });
    saveArtifact(`header-${label}-${width}.png`, await page.locator('.topbar').screenshot());
  }
  if (before) await page.setViewportSize(before);
  return rows;
}

// Bars: on a desktop width one row of controls and the pitch on one line (two rows at most,
// 70 px; at 1280 px with the shared-result badge it was 122 px, the pitch on six lines); on the
// phone the pitch wraps to two lines at most. Nowhere a horizontal scroll.
export const HEADER_BARS = { desktopPx: 70, desktopPitchLines: 1, phonePitchLines: 2 };

/** The rows headerAt measured that break a bar, as sentences (empty: the header fits). */
export function headerMisfits(rows) {
  const out = [];
  for (const r of rows) {
    const phone = r.width < 720;
    if (r.overflowPx > 0) out.push(`${r.width} px: the page scrolls ${r.overflowPx} px sideways`);
    if (!phone && r.headerPx > HEADER_BARS.desktopPx) out.push(`${r.width} px: header ${r.headerPx} px high`);
    const lines = phone ? HEADER_BARS.phonePitchLines : HEADER_BARS.desktopPitchLines;
    if (r.pitchLines > lines) out.push(`${r.width} px: the pitch on ${r.pitchLines} lines`);
  }
  return out;
}

/** One line per width for a test's diagnostics: "1280 px 66 px high, pitch 1 line(s); ...". */
export function headerSummary(rows) {
  return rows.map((r) => `${r.width} px ${r.headerPx} px high, pitch ${r.pitchLines} line(s)`).join('; ');
}
