// Duet solver - the multiresolution driver: Lv0 on keyframes in chunks (lv0_chunks.h), the
// preview (keyframe displacements interpolated into the in-betweens) of each window as soon as
// the chunks it reads are solved, and the Lv1 windows, all as tasks of one pool of threads.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A thread takes, in playback order from the playhead (wrapping round), the first window not
// yet taken: if its preview is ready, the window; else the first chunk it needs that no thread
// has taken; else it looks further on, and waits when nothing is left to take. The window
// under the playhead is so solved first, its chunk just before it, and the rest of the take
// follows outward; memory is that of the tasks in flight. The results do not depend on the
// order or the thread count: a chunk sees only the reference, a window only the preview.
#pragma once

#include "solver/retarget.h"

namespace duet {

int morphIterationsOf(int iterations, double fraction);

// Fills res.positions, preview, windows, lv0Stats, lv1Stats, lv0Ms, lv1Ms, cancelled from
// res.keyframes; rethrows a task's failure after every thread has stopped.
void runMultiresolution(const SolveContext& ctx, const Targets& targets, RetargetResult& res,
                        const ProgressFn& progress, const CancelFn& cancel, RunControl* control);

}  // namespace duet
