// How the demo scene opens: already retargeted (the Lead taller, the Follow smaller), so the
// first solve shows what the method does; at 1.00 / 1.00 nothing would change. Only the demo:
// a user's own clips open at 1. Read by the editor (web/src/app/demo-scene.js) and its tests.
export const DEMO_SCALES = [1.2, 0.85];

// The demo is one real two-person capture, CMU take 22/23 #17 ("rush up, arm wrestle"): its
// input has no capsule overlap (the synthetic dance in make-demo-scene.js overlapped 73 mm on
// every frame) and at DEMO_SCALES the naive retarget loses the grip (contact error 115 mm
// against the result's 10 mm). scripts/make-demo.mjs copies the two files, unchanged, from the
// CMU folder (DUET_DATA_DIR, default ../shared/data/cmu) into public/demo; CMU's terms allow
// including the data in a product as long as the acknowledgement below stays with it.
export const DEMO_PAIR = Object.freeze({
  files: ['22_17.bvh', '23_17.bvh'],
  characters: ['Lead', 'Follow'],
  title: 'Demo: rush up, arm wrestle (CMU take 22/23 #17)',
});

/** CMU's acknowledgement (../shared/data/cmu/README.txt), shown in the About view and written beside the demo. */
export const DEMO_CREDIT = Object.freeze({
  source: 'CMU Graphics Lab Motion Capture Database, http://mocap.cs.cmu.edu/',
  acknowledgement:
    'The data used in this project was obtained from mocap.cs.cmu.edu. ' +
    'The database was created with funding from NSF EIA-0196217.',
  conversion: 'BVH conversion by Bruce Hahne ("cgspeed", cmuconvert-mb2).',
  terms:
    'Free to use for research and may be included in commercially sold products; the data itself may not be ' +
    'resold directly (even converted).',
});
