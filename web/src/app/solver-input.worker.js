// Duet - a long take's solver input built off the page's thread (issue 14: buildSolverInput of a
// 10-minute take is seconds of forward kinematics). Started per build by solver-input-client.js.
// SPDX-License-Identifier: GPL-3.0-or-later
//   in:  { scene, fps }  (a Scene without props or targets: plain data)
//   out: { input } (its positions transferred; vertexInfo without positionsAt, a function that
//        does not cross) or { error }
import { buildSolverInput } from '../../../core/solver/solver-input.js';

self.onmessage = ({ data: { scene, fps } }) => {
  try {
    const input = buildSolverInput(scene, { fps });
    const { positionsAt, ...vertexInfo } = input.vertexInfo;
    self.postMessage({ input: { ...input, vertexInfo } }, [input.positions.buffer]);
  } catch (e) {
    self.postMessage({ error: (e && e.message) || String(e) });
  }
};
