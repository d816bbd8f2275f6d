// Duet solver - the data that crosses the solver's API: a scene as arrays (no files, no
// skeleton formats), settings, and results. Units: metres, frames (at the scene's fps).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "settings_defaults.h"  // generated from core/solver/settings-schema.js (build/*/generated)
#include "solver/setting_enums.h"

namespace duet {

// Body-segment classes that per-segment scale factors address.
enum Segment : int { kSpine = 0, kHead = 1, kArms = 2, kLegs = 3, kSegmentCount = 4 };

// A bone of one character: the segment between parent vertex a and child vertex b. It is a
// bone-length constraint and a collision capsule of the given radius (metres, before scaling).
struct Bone {
  int a = 0, b = 0;
  int character = 0;
  int segment = kSpine;
  double radius = 0.05;      // capsule radius before the user's scale (metres)
  double mass = 0.0;         // fraction of the character's body mass carried by this segment
  double lengthScale = 1.0;  // the target rig's rest length / the capture's reference length
  // the capture's own capsule radius (metres, before the user's scale): the input's overlaps are
  // measured with it; below 0: the same as radius (scenes without a rig, or without section CRAD)
  double captureRadius = -1.0;
};

// A foot: the vertices that touch the floor. ankle is the heel proxy, toe the ball of the foot.
struct Foot {
  int ankle = -1, toe = -1;
};

struct CharacterInfo {
  int root = 0;            // vertex of the root joint (hips)
  std::vector<Foot> feet;  // usually left and right
};

// A user's rig's rigid shape around one of its joints (core/rig/shape.js): the vertex of the
// joint (root) and the vertices held at fixed offsets in its frame, with their rest offsets
// (metres, the rig's rest pose, before the user's scale) and the segment whose user scale they
// grow by. The rig shape term (terms/rig_shape_term.h) holds them.
struct ShapePoint {
  int vertex = 0;
  int segment = kSpine;
  std::array<double, 3> offset{0, 0, 0};
};
struct ShapeCluster {
  int character = 0;
  int root = 0;
  std::vector<ShapePoint> points;
};

// A prop: a rigid object in the scene (a carried box, a chair, a wall). It is a character without
// bones or feet whose vertices are sample points of its box: points[0..7] are the box corners,
// corner k at +x if bit 0 of k, +y if bit 1, +z if bit 2 (in the box's own frame); the rest are
// more points on its surface (a mesh prop's: spread over its hull). A moving prop is solved as a rigid body (its
// points' distances held, x the scale of character scaleWith, or 1 when -1); a fixed prop never moves (hard
// constraint).
struct Prop {
  int character = 0;  // the SceneInput::characters entry the prop's vertices belong to
  bool fixed = false;
  int scaleWith = -1;       // a body character, or -1: the prop keeps its size
  std::vector<int> points;  // vertex indices, at least the 8 corners
  // its mesh's convex hull, planes a . s <= b (a, b) in the box's fractions s (geometry/prop_shape.h);
  // none: the box is its shape
  std::vector<std::array<double, 4>> hull;
};

// The reference motion: every frame's vertex positions for all characters in one world frame.
struct SceneInput {
  int frames = 0;
  int vertices = 0;
  double fps = 30.0;
  std::vector<double> positions;     // frames * vertices * 3, metres, Y up
  std::vector<int> vertexCharacter;  // vertices
  std::vector<Bone> bones;           // parents before children within a character
  std::vector<CharacterInfo> characters;
  double floorY = 0.0;                      // height of the floor
  std::vector<ShapeCluster> shapeClusters;  // the target rigs' rigid shapes (none: scaled copies)
  std::vector<Prop> props;                  // their characters come after the bodies' (api/solver_codec.h)
};

// A user's posture edit: vertex should be at target at frame, fading linearly to nothing
// over fadeIn frames before and fadeOut frames after.
struct PositionEdit {
  int vertex = 0;
  int frame = 0;
  std::array<double, 3> target{0, 0, 0};
  int fadeIn = settings_defaults::editFadeFrames, fadeOut = settings_defaults::editFadeFrames;
  double weight = 0.0;  // 0 means "use Weights::edit"
};

// A user's pinned contact: vertices a and b (of any characters) held at their captured distance
// over frames [from, to], fading like an edit (solver/terms/pin_contact_term.h has the formula).
struct PinContact {
  int a = 0, b = 0;
  int from = 0, to = 0;
  int fadeIn = settings_defaults::editFadeFrames, fadeOut = settings_defaults::editFadeFrames;
  double weight = 0.0;    // 0 means "use Weights::pin"
  double distance = 0.0;  // metres; 0 means "the input's distance at each frame, scaled"
};

// Energy and constraint weights (the paper's: acceleration 0.2, bone 4, collision 5,
// balance 5, position 0.4; Laplacian deformation 1; the velocity term is ours). The values and
// their reasons: core/solver/settings-schema.js (w.*) and wasm/BENCHMARKS.md.
struct Weights {
  double laplacian = settings_defaults::weights_laplacian;
  double acceleration = settings_defaults::weights_acceleration;
  double velocity = settings_defaults::weights_velocity;
  double bone = settings_defaults::weights_bone;
  double collision = settings_defaults::weights_collision;
  double separation = settings_defaults::weights_separation;
  double balance = settings_defaults::weights_balance;
  double position = settings_defaults::weights_position;
  double edit = settings_defaults::weights_edit;
  double ground = settings_defaults::weights_ground;
  double approach = settings_defaults::weights_approach;
  double contact = settings_defaults::weights_contact;
  double rigShape = settings_defaults::weights_rigShape;
  double rigid = settings_defaults::weights_rigid;
  double propCollision = settings_defaults::weights_propCollision;
  double pin = settings_defaults::weights_pin;
};

// The solver's settings. Every scalar one is declared in core/solver/settings-schema.js (its
// default, range, unit and reason); the defaults here are that schema's, generated.
struct Settings {
  Method method = settings_defaults::method;
  Solver solver = settings_defaults::solver;
  bool backtracking = settings_defaults::backtracking;
  int anderson = settings_defaults::anderson;
  std::vector<double> scale;                                    // per character, uniform
  std::vector<std::array<double, kSegmentCount>> segmentScale;  // per character, x uniform
  int spIterations = settings_defaults::spIterations;
  int lv0Iterations = settings_defaults::lv0Iterations;
  int lv1Iterations = settings_defaults::lv1Iterations;
  double boneErrorBar = settings_defaults::boneErrorBar;
  int lv0MaxIterations = settings_defaults::lv0MaxIterations;
  double boneWeightAboveBar = settings_defaults::boneWeightAboveBar;
  int polishIterations = settings_defaults::polishIterations;
  int separationIterations = settings_defaults::separationIterations;
  double morphFraction = settings_defaults::morphFraction;
  KeyframeMethod keyframeMethod = settings_defaults::keyframeMethod;
  int keyframeCount = settings_defaults::keyframeCount;
  int maxGap = settings_defaults::maxGap;
  int lv0Chunk = settings_defaults::lv0Chunk;
  int lv0Overlap = settings_defaults::lv0Overlap;
  bool collisions = settings_defaults::collisions;
  bool balance = settings_defaults::balance;
  bool groundPoints = true;  // not a setting: the tests switch the ground rows off
  // not a setting: MR's separation pass (separation.h) weighs capsule pairs of different characters by
  // Weights::separation
  bool separating = false;
  bool rotationInvariant = settings_defaults::rotationInvariant;
  bool cleanFootSkate = settings_defaults::cleanFootSkate;
  bool traceEnergy = settings_defaults::traceEnergy;
  Weights weights;
  std::vector<PositionEdit> edits;
  std::vector<PinContact> pins;
  int threads = settings_defaults::threads;
  int playhead = settings_defaults::playhead;
};

// Per-iteration statistics of one spacetime problem.
struct IterationStats {
  int iteration = 0;
  double boneErrorPct = 0;  // eq. 5 over the problem's free frames
  double energy = -1;       // objective after the iteration (-1: not computed, see traceEnergy)
  double ms = 0;            // since the problem was set up (its factorisation included)
  int activeCollisions = 0;
  int activeBalance = 0;
  std::vector<double> termEnergy;  // per row of terms/term_table.cpp, where energy is computed
};

// Progress report: stage ("preprocess", "lv0", "lv1", "sp"), done and total units of it.
struct Progress {
  std::string stage;
  int done = 0, total = 0;
  int windowFirst = -1, windowLast = -1;  // the frames a finished Lv1 window covers
};
using ProgressFn = std::function<void(const Progress&)>;
using CancelFn = std::function<bool()>;  // true: stop at the next iteration boundary

}  // namespace duet
