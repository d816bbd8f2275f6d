// Which code the page's long main-thread tasks ran (issue 14): a CDP CPU profile of the page
// (Profiler domain, 1 ms samples) split into busy stretches (consecutive samples that are not
// "(idle)", gaps under GAP_MS), and for each stretch over `minMs` the functions that took most
// of it, inclusive (a frame counts once per sample however deep it recurses), the page's own
// code first. Built bundles are minified: profile a build made with --minify false for names.
//   const p = await startProfile(page);  ...  const profile = await p.stop();
//   busyStretches(profile, { minMs: 200 }) -> [{ atMs, ms, top: [{ fn, ms }] }]
const GAP_MS = 2;
const IDLE = new Set(['(idle)', '(garbage collector)']);

export async function startProfile(page) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 1000 });
  await cdp.send('Profiler.start');
  return {
    async stop() {
      const { profile } = await cdp.send('Profiler.stop');
      await cdp.detach();
      return profile;
    },
  };
}

/** A frame's readable name: function, file and line (the built bundle's file names keep their hash). */
function frameName(cf) {
  const file = cf.url ? cf.url.replace(/^.*\//, '').replace(/-[A-Za-z0-9_]{8}\.js$/, '.js') : '';
  return `${cf.functionName || '(anonymous)'}${file ? ` ${file}:${cf.lineNumber + 1}` : ''}`;
}

export function busyStretches(profile, { minMs = 200, top = 14 } = {}) {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map();
  for (const n of profile.nodes) for (const c of n.children ?? []) parent.set(c, n.id);
  const stackOf = new Map();
  const stack = (id) => {
    if (!stackOf.has(id)) {
      const names = [];
      for (let k = id; k !== undefined; k = parent.get(k)) names.push(frameName(byId.get(k).callFrame));
      stackOf.set(id, [...new Set(names)]);
    }
    return stackOf.get(id);
  };
  const t0 = profile.startTime;
  const out = [];
  let cur = null;
  let t = t0;
  profile.samples.forEach((id, i) => {
    t += profile.timeDeltas[i];
    const name = byId.get(id).callFrame.functionName;
    const dt = (profile.timeDeltas[i + 1] ?? 1000) / 1000;
    if (IDLE.has(name) || name === '(root)') {
      if (cur && (t - cur.end) / 1000 > GAP_MS) {
        out.push(cur);
        cur = null;
      }
      return;
    }
    if (!cur) cur = { start: t, end: t, counts: new Map() };
    cur.end = t + dt * 1000;
    for (const fn of stack(id)) cur.counts.set(fn, (cur.counts.get(fn) ?? 0) + dt);
  });
  if (cur) out.push(cur);
  return out
    .map((s) => ({ atMs: (s.start - t0) / 1000, ms: (s.end - s.start) / 1000, counts: s.counts }))
    .filter((s) => s.ms >= minMs)
    .map(({ atMs, ms, counts }) => ({
      atMs,
      ms,
      top: [...counts]
        .filter(([fn]) => fn !== '(root)' && fn !== '(program)')
        .sort((a, b) => b[1] - a[1])
        .slice(0, top)
        .map(([fn, v]) => ({ fn, ms: Math.round(v) })),
    }));
}
