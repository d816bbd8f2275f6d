// The numbers the engine's shared memory and return values carry, named once. The C++ enums
// (build/*/generated/engine_codes.h, read by wasm/src/solver/retarget.* and wasm/src/api/) are
// generated from this file (scripts/gen-engine-headers.mjs); the JS bridge (wasm-engine.js) and
// the solve session read the names. wasm-engine.d.ts types them.
// SPDX-License-Identifier: GPL-3.0-or-later

/** duet_solver_stage(): where an asynchronous run is (RunControl::stage). */
export const STAGE = Object.freeze({ idle: 0, keyframes: 1, lv0: 2, lv1: 3, done: 4, cancelled: 5, error: 6 });

/**
 * duet_solver_window_states(): per Lv1 window (RunControl::windowState); previewed: its Lv0 preview is final;
 * drafted: a draft of it (its Lv0 chunk before the bone stages) is in the live buffer.
 */
export const WINDOW_STATE = Object.freeze({ pending: 0, solving: 1, solved: 2, previewed: 3, drafted: 4 });

/** How far a window's preview has come: 0 none, 1 a draft, 2 final (previewed, or past it). */
export const previewLevel = (state) => (state === WINDOW_STATE.pending ? 0 : state === WINDOW_STATE.drafted ? 1 : 2);

/** duet_solver_run() and duet_solver_finish(): how a run ended (negative: an error, duet_last_error()). */
export const RUN_STATUS = Object.freeze({ done: 0, cancelled: 1 });

/** duet_solver_keyframe_error()'s method argument. */
export const KEYFRAME_METHOD = Object.freeze({ fd: 0, cs: 1 });

/** The stage's name ('lv1') for its code. */
export const stageName = (code) => Object.keys(STAGE).find((k) => STAGE[k] === code) ?? `unknown stage ${code}`;

/** A run that has stopped (done, cancelled or failed): finish() may be called. */
export const runStopped = (code) => code >= STAGE.done;

/** Past the Lv0 stage and still running: the keyframes' preview is there. */
export const previewReady = (code) => code === STAGE.lv1 || code === STAGE.done;
