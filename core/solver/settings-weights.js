// The solver's energy weights: the settings rows `w.NAME` of core/solver/settings-schema.js (read that file's
// header for what an entry holds). Each weight scales one term of wasm/src/solver/terms/.
// SPDX-License-Identifier: GPL-3.0-or-later

// hint: the editor's one line of help beside the field (the weight is shown there), or false (it is not)
const weight = (name, def, label, help, hint = false) => ({
  key: `w.${name}`,
  type: 'number',
  default: def,
  min: 0,
  max: 1e6,
  unit: 'weight',
  help,
  cpp: `weights.${name}`,
  js: `weights.${name}`,
  ...(hint ? { ui: { label, max: 1000, hint } } : {}),
});

export const WEIGHT_SETTINGS = [
  weight(
    'laplacian',
    0.05,
    'Laplacian',
    'Laplacian deformation energy (the paper leaves its scale open)',
    "keeps the interaction mesh's local shape (the paper's main term)",
  ),
  // 0.2 (the paper's) -> 15: measured from the naive retarget, it holds the input's detail at the
  // scaled size (detail kept at +-20 % 0.83-0.84 -> 0.91-0.92 on the tuning takes 18_01, 22_12;
  // wasm/BENCHMARKS.md, "Fidelity, second part")
  weight(
    'acceleration',
    15,
    'Acceleration',
    'acceleration of the displacement from the naive retarget (paper: 0.2)',
    "keeps the motion as smooth as the capture's",
  ),
  weight(
    'velocity',
    0.3,
    'Velocity',
    'velocity of the displacement: holds the low-frequency drift',
    "keeps the joints' speeds close to the capture's",
  ),
  weight('bone', 4, 'Bone length', 'bone lengths (paper: 4)', 'holds the bones at their scaled lengths'),
  weight('collision', 5, 'Collision', 'capsule interpenetration (paper: 5)', "pushes the bodies' capsules apart"),
  // the collision weight of MR's separation pass (solver/separation.h), on the frames still overlapping
  weight('separation', 1000, 'Separation', 'collision weight of the separation pass (separationIterations)', false),
  // 5 (paper) -> 20, only with Balance on: the lean carry at 1.1 x supported on 92.5 -> 100 % of frames (bench:props)
  weight(
    'balance',
    20,
    'Balance',
    'centre of gravity over the support polygon, with Balance on (paper: 5)',
    'keeps each centre of gravity over the feet (with Balance on)',
  ),
  weight(
    'position',
    0.02,
    'Position (layout)',
    'morph targets (root layout), scaled with the Laplacian',
    'keeps each performer near where naive scaling puts them',
  ),
  weight(
    'contact',
    60,
    'Contact',
    'distance of close inter-character pairs',
    'holds touching body parts at their captured distance',
  ),
  weight(
    'edit',
    4,
    'Posture edit',
    "user posture edits (an edit's own weight overrides it)",
    'how strongly a posture edit pulls its joint',
  ),
  weight('ground', 1, 'Ground', 'rows of the fixed ground points in the Laplacian', false),
  weight('approach', 4, 'Approach', 'feet eased into and out of their plants', false),
  // tuned on 18_01 and 22_07 (20 to 10000), 100 and 1000 run on all five takes: wasm/README.md
  weight('rigShape', 1000, 'Rig shape', "a user's rig's rigid shapes (terms/rig_shape_term.h)", false),
  // a moving prop's point distances: 0.1 % rigidity needs ~250 x bone (bench/props.mjs)
  weight('rigid', 1000, 'Prop rigidity', "a moving prop's point distances (terms/prop_rigidity_term.h)", false),
  // capsules out of props: they face the props' contacts (60); residual depth 0.1-0.2 mm (bench/props.mjs)
  weight('propCollision', 1000, 'Prop collision', 'capsules out of the props (terms/prop_collision_term.h)', false),
  // a pinned pair against the scaling: 100 holds the demo's hand on the shoulder at 1.2/0.85 (tests/cross/pin.test.js)
  weight('pin', 100, 'Pinned contact', "user-pinned joint pairs (a pin's own weight overrides it)", false),
];
