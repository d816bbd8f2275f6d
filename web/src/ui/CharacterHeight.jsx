// A character's height at its scale, in cm: the vertical extent of its joints (end sites
// included) on the first frame as drawn (metres) times the uniform scale. A guide for
// choosing the scale ("a 1.70 m actor as a 1.90 m one"), not a measurement of the mesh.
export function figureHeightM(figure) {
  const J = figure?.parents?.length ?? 0;
  const first = figure?.firstFrame;
  if (!J || !first || first.length < 3 * J) return null;
  let lo = Infinity,
    hi = -Infinity;
  for (let j = 0; j < J; j++) {
    const y = first[3 * j + 1];
    lo = Math.min(lo, y);
    hi = Math.max(hi, y);
  }
  return hi > lo ? hi - lo : null;
}

export function CharacterHeight({ figure, name, scale, index }) {
  const h = figureHeightM(figure);
  if (h === null) return null;
  const cm = Math.round(h * scale * 100);
  return (
    <p
      className="character-height dim"
      data-testid={`height-${index}`}
      data-cm={cm}
      title={`The height of ${name} at this scale (${Math.round(h * 100)} cm at 1.00)`}
    >
      Height ≈ <strong>{cm}</strong> cm
    </p>
  );
}
