// Duet solver - the per-frame part of the targets (naive retarget, plants, approaches), made
// for a range of frames when a problem first needs it. Made over the whole take before the run
// (14-33 ms natively, 28 ms in WASM on a 10-minute take, under load), they were work the
// playhead's first window waited for though it reads a few hundred frames of them; now the
// playhead's Lv0 chunk makes its own frames' and the rest come with their chunks and windows. A
// plant group (a foot's phases that overlap or touch) is made whole by the first block that
// reaches it, so the values do not depend on the order the blocks are made in: the same as
// makeTargets' over the take, bit for bit (makeTargets is this over every frame).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <mutex>
#include <vector>

#include "solver/targets.h"

namespace duet {

class FrameTargets {
 public:
  // t: from boneTargets (its per-frame arrays allocated, nothing in them yet). Keeps references.
  FrameTargets(const SceneInput& scene, const Preprocessed& pre, const Settings& settings, Targets& t);
  // Frames first..last of t.naive, t.planted, t.plantTarget and t.approach are made (once);
  // safe from any thread, and what it made is then read without the lock.
  void ensure(int first, int last);

 private:
  struct Group {
    int foot;            // index into feet_
    int first, last;     // frames
    int phase0, phase1;  // [phase0, phase1) of phases_
  };
  struct FootInfo {
    const Foot* foot;
    double k, length;  // the foot bone's scale and target length (-1: no foot bone)
  };
  struct Phase {
    int a, b, v;
  };
  void makeBlock(int block);
  void makeNaive(int first, int last);
  void makeGroup(const Group& g);

  const SceneInput& s_;
  const Preprocessed& pre_;
  const Settings& st_;
  Targets& t_;
  std::mutex mutex_;
  std::vector<char> blockDone_, naiveDone_, groupDone_;
  std::vector<FootInfo> feet_;
  std::vector<Phase> phases_;  // per foot, sorted by start, concatenated
  std::vector<Group> groups_;  // in frame order per foot
  std::vector<char> done_;     // naiveRetarget's scratch
  std::vector<double> legFactor_;
  int approachFrames_ = 1;
};

}  // namespace duet
