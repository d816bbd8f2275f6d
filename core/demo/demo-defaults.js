// How the demo scene opens: already retargeted (the Lead taller, the Follow smaller), so the
// first solve shows what the method does; at 1.00 / 1.00 nothing would change. Only the demo:
// a user's own clips open at 1. Read by the editor (web/src/app/demo-scene.js) and its tests.
export const DEMO_SCALES = [1.2, 0.85];
