// Materials kept for the page's life, one per look, shared by every object drawn with that look.
// three frees a shader program with the last material that uses it, so a material made per take
// (or per rig, per prop) and disposed with it had the next take's objects link the same program
// again: on its first draw the page waited for the link (getProgramInfoLog), 0.1-2 s under
// SwiftShader for a MeshStandardMaterial (bench/README.md, "Shader programs"). The set is small
// (a few opacities, the character and prop colours), so none is ever disposed.
const MATERIALS = new Map();

/** The material for `key`, made by `make()` the first time. Callers never dispose or mutate it. */
export function sharedMaterial(key, make) {
  if (!MATERIALS.has(key)) MATERIALS.set(key, make());
  return MATERIALS.get(key);
}
