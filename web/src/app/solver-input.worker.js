// Duet - the take worker (issue 14): a scene's solver input built off the page's thread (a
// 10-minute take's is seconds of forward kinematics), kept here, and what is computed over every
// frame of it: the naive retarget at the document's scales and the frames where naive and a
// finished result break the interaction (the timeline's rows). Started once per page by
// solver-input-client.js. SPDX-License-Identifier: GPL-3.0-or-later
//   { type: 'build', id, scene, fps } -> { id, input, bytes }: buildSolverInput(scene, { fps }) with
//        its positions on shared memory (shared-arrays.js; else a copy, transferred), vertexInfo
//        without positionsAt (a function does not cross: the client puts it back), and
//        encodeSolverInput's bytes (transferred: the solver worker's setScene takes them as they are).
//        The input stays here, as `id`, for the requests below, until it is released: the page
//        keeps showing an input while the next one is built (a new offset), so both are held then.
//   { type: 'release', id, input: id } -> {}   (the page no longer shows that input)
//   { type: 'naive', id, input: id, scales }  -> { id, positions }   (naiveRetarget, transferred)
//   { type: 'breaks', id, input: id, scales, plants, positions } -> { id, naive, result }
//        (breakFrames of naive at the run's scales and of the run's positions; result null without them)
//   a failure -> { id, error }
import { buildSolverInput, encodeSolverInput } from '../../../core/solver/solver-input.js';
import { naiveRetarget, scaledRadii } from '../../../core/solver/naive-retarget.js';
import { breakFrames } from '../model/naive-breaks.js';
import { canShare, shared } from '../solver/shared-arrays.js';

const held = new Map(); // id -> an input built here and not yet released: what naive and breaks read

function heldInput(id) {
  const input = held.get(id);
  if (!input) throw new Error('that solver input is no longer held');
  return input;
}

/** A typed array for the reply and the transfer list that moves it (none when it is shared). */
function sendable(array, keep) {
  if (canShare()) return { array: shared(array), transfer: [] };
  const copy = keep ? array.slice() : array;
  return { array: copy, transfer: [copy.buffer] };
}

const handlers = {
  build({ id, scene, fps }) {
    const input = buildSolverInput(scene, { fps });
    const bytes = encodeSolverInput(input);
    const positions = sendable(input.positions, true);
    if (canShare()) input.positions = positions.array; // the page and this worker read one array
    held.set(id, input);
    const { positionsAt, ...vertexInfo } = input.vertexInfo;
    return {
      reply: { input: { ...input, positions: positions.array, vertexInfo }, bytes },
      transfer: [bytes.buffer, ...positions.transfer],
    };
  },
  naive({ input, scales }) {
    const { array, transfer } = sendable(naiveRetarget(heldInput(input), scales), false);
    return { reply: { positions: array }, transfer };
  },
  breaks({ input, scales, plants, positions }) {
    const solverInput = heldInput(input);
    const opts = { plants, radii: scaledRadii(solverInput, scales) };
    return {
      reply: {
        naive: breakFrames(solverInput, naiveRetarget(solverInput, scales), opts),
        result: positions ? breakFrames(solverInput, positions, opts) : null,
      },
      transfer: [],
    };
  },
  release({ input }) {
    held.delete(input);
    return { reply: {}, transfer: [] };
  },
};

self.onmessage = ({ data }) => {
  try {
    const { reply, transfer } = handlers[data.type](data);
    self.postMessage({ ...reply, id: data.id }, transfer);
  } catch (e) {
    self.postMessage({ id: data.id, error: (e && e.message) || String(e) });
  }
};
