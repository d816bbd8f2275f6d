// Duet solver - what the settings ask of the scene: scaled bone lengths and capsule radii,
// the naive retarget (each character scaled on its own about its ground-projected root, what
// ordinary retargeting tools do; it is the morph layout and the baseline of the measures), and
// the hard positions of planted feet.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "solver/frame_array.h"
#include "solver/preprocess.h"
#include "solver/types.h"

namespace duet {

// A bone's target length is userScale x lengthScale x its reference length: the user's scale
// (character x segment, the settings) times the scene's own factor (the target rig's rest length
// over the capture's, Bone::lengthScale). Its capsule radius is given for the target rig, so only
// the user's scale applies to it.
struct Targets {
  std::vector<double> boneScale;    // per bone: userScale x lengthScale (what the geometry scales by)
  std::vector<double> radiusScale;  // per bone: userScale (what the capsule radius scales by)
  std::vector<double> boneLength;   // per bone, metres
  std::vector<double> boneRadius;   // per bone, metres
  std::vector<double> vertexScale;  // per mesh vertex: mean boneScale of its bones (ground: 1)
  // per mesh vertex: mean user scale (radiusScale) of its bones. Contacts keep the capture's
  // distances times this: a target rig's proportions (lengthScale) move its joints, not the gap
  // between two performers' hands (the measure, metrics.h, compares with the capture's gap).
  std::vector<double> contactScale;
  FrameArray naive;              // frames * vertices * 3
  std::vector<uint8_t> planted;  // frames * vertices
  FrameArray plantTarget;        // frames * vertices * 3 (valid where planted; else 0 once made)
  // Soft targets that carry a foot into and out of its plant: in the few frames around a phase
  // the foot is pulled toward its naive path shifted by the plant's offset, fading out, so the
  // fixed plant position is not a jump (a velocity spike) from the free motion.
  struct Approach {
    int vertex;
    double target[3];
    double weight;
  };
  std::vector<std::vector<Approach>> approach;  // per frame
};

// Scale of the mesh edge (r, q) for the Laplacian targets: the mean of its vertices' scales,
// except that an edge to a fixed ground point takes its body vertex's scale (the floor does not
// grow, and a mean would pull a shrunk body up off its feet).
inline double edgeScale(const Targets& t, int r, int q, int sceneVertices) {
  if (r >= sceneVertices) return t.vertexScale[q];
  if (q >= sceneVertices) return t.vertexScale[r];
  return 0.5 * (t.vertexScale[r] + t.vertexScale[q]);
}

// The user's scale factor of bone b under the settings (character x segment; no lengthScale).
double boneScaleOf(const Bone& b, const Settings& settings);

std::vector<double> naiveRetarget(const SceneInput& scene, const Settings& settings);
// One frame of it into out (vertices * 3); legFactor from legFactors, done is scratch.
std::vector<double> legFactors(const SceneInput& scene);
void naiveFrame(const SceneInput& scene, const Settings& settings, const std::vector<double>& legFactor, int frame,
                double* out, std::vector<char>& done);

// Throws std::invalid_argument for settings that do not fit the scene (what makeTargets checks
// first; alone, it costs nothing per frame).
void validateSettings(const SceneInput& scene, const Settings& settings);

// The per-bone and per-vertex targets; the per-frame arrays allocated but not made yet
// (FrameTargets makes them, frame range by frame range). Throws as makeTargets.
Targets boneTargets(const SceneInput& scene, const Preprocessed& pre, const Settings& settings);

// Every target over every frame. Throws std::invalid_argument for settings that do not fit the scene.
Targets makeTargets(const SceneInput& scene, const Preprocessed& pre, const Settings& settings);

}  // namespace duet
