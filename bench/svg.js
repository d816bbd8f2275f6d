// SVG text for the benchmark plots (figure3-svg.js, length-svg.js, equal-time-svg.js): elements
// from attribute objects, so a plot's code says what it draws and no line runs past the limit.
// Attributes are written in the order given; undefined, null and false ones are left out.

const attrs = (a) =>
  Object.entries(a)
    .filter(([, v]) => v !== undefined && v !== null && v !== false)
    .map(([k, v]) => ` ${k}="${v}"`)
    .join('');

/** One element: <name .../> without content, <name ...>content</name> with it. */
export const el = (name, a = {}, content = null) =>
  content === null ? `<${name}${attrs(a)}/>` : `<${name}${attrs(a)}>${content}</${name}>`;

/** The opening <svg> tag, a white background and the title centred on top (14 px). */
export function svgStart({ width, height, fontSize, title }) {
  const head = {
    xmlns: 'http://www.w3.org/2000/svg',
    width,
    height,
    'font-family': 'sans-serif',
    'font-size': fontSize,
  };
  const open = `<svg${attrs(head)}>`;
  const background = el('rect', { width: '100%', height: '100%', fill: 'white' });
  return open + background + el('text', { x: width / 2, y: 18, 'text-anchor': 'middle', 'font-size': 14 }, title);
}

/** The x and y axes of a plot whose area is the SVG less `pad`, and the closing tag. */
export function axesEnd(pad, width, height) {
  const bottom = height - pad.b;
  return (
    el('line', { x1: pad.l, y1: bottom, x2: width - pad.r, y2: bottom, stroke: 'black' }) +
    el('line', { x1: pad.l, y1: pad.t, x2: pad.l, y2: bottom, stroke: 'black' }) +
    '</svg>\n'
  );
}

/** A horizontal grid line from x1 to x2 at y, its label right-aligned `gap` px left of x1. */
export const gridY = (x1, x2, y, label, { stroke = '#ddd', gap = 6 } = {}) =>
  el('line', { x1, x2, y1: y, y2: y, stroke }) + el('text', { x: x1 - gap, y: y + 4, 'text-anchor': 'end' }, label);

/** A legend entry: a short bar of the colour at (x, y) and the name beside it. */
export const legendBar = (x, y, colour, name) =>
  el('rect', { x, y, width: 12, height: 3, fill: colour }) + el('text', { x: x + 18, y: y + 5 }, name);

/** A polyline through [[x, y], ...] (pixels, one decimal), dashed or solid. */
export const polyline = (points, colour, dashed = false) =>
  el('polyline', {
    fill: 'none',
    stroke: colour,
    'stroke-width': 2,
    'stroke-dasharray': dashed && '6 4',
    points: points.map(([x, y]) => `${x.toFixed(1)},${y.toFixed(1)}`).join(' '),
  });
