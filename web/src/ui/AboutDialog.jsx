// "About": what Duet does, the method, the engine's state (cross-origin isolation, module
// version, threads: moved here from the header), credits (CMU's acknowledgement for the demo
// capture, the libraries) and the licence. A native <dialog>: Esc and "Close" close it.
import { useEffect, useRef } from 'react';
import { DEMO_CREDIT, DEMO_PAIR } from '../../../core/demo/demo-defaults.js';
import { shortVersion } from './StatusLine.jsx';

export function AboutDialog({ open, onClose, isolated, solver }) {
  const ref = useRef(null);
  useEffect(() => {
    const d = ref.current;
    if (!d) return;
    if (open && !d.open) d.showModal();
    if (!open && d.open) d.close();
  }, [open]);
  return (
    <dialog ref={ref} className="about" aria-labelledby="about-title" onClose={onClose} data-testid="about">
      <h2 id="about-title">About Duet</h2>
      <p>
        Duet retargets a close two-person motion capture (a handshake, a dance, an arm wrestle) to performers of other
        sizes or onto your own characters, and keeps what makes it an interaction: hands stay where they touch, feet
        stay planted, bodies do not pass through each other. Scaling each performer on its own (the naive retarget)
        loses all three; the view and the measures show both.
      </p>
      <h3>The method</h3>
      <p>
        The multiresolution Interaction Mesh: the joints of both performers (and the floor) are tied by a mesh of
        tetrahedra, and the retargeted motion keeps each joint&apos;s place in that mesh (its Laplacian coordinates)
        while the bones take their new lengths. The clip is first solved on a few keyframes (Lv0), then each window
        between keyframes on its own and in parallel (Lv1), so the result streams in as you watch. Collision capsules,
        foot plants and an optional balance term keep it physically plausible.
      </p>
      <h3>Engine</h3>
      <ul className="engine-status" data-testid="engine-status">
        <li>{isolated ? 'Cross-origin isolated' : 'Not cross-origin isolated: WASM threads unavailable'}</li>
        {solver.state === 'ready' && (
          <li title={solver.version}>
            WASM {shortVersion(solver.version)} · {solver.threads} thread{solver.threads === 1 ? '' : 's'}
          </li>
        )}
        {solver.state === 'loading' && <li>Solver loading…</li>}
        {solver.state === 'error' && <li>Solver error: {solver.error}</li>}
      </ul>
      <h3>Credits</h3>
      <p data-testid="demo-credit">
        The demo is {DEMO_PAIR.title.replace(/^Demo: /, '')}, from the {DEMO_CREDIT.source}. “
        {DEMO_CREDIT.acknowledgement}” {DEMO_CREDIT.conversion}
      </p>
      <p>Built with Eigen, CGAL, spade, Emscripten, React, three.js and Fastify.</p>
      <h3>Licence</h3>
      <p>Duet is free software under the GNU General Public License, version 3 or later (GPL-3.0-or-later).</p>
      <form method="dialog">
        <button type="submit" className="small-button">
          Close
        </button>
      </form>
    </dialog>
  );
}
