// Duet solver - the data that crosses the solver's API: a scene as arrays (no files, no
// skeleton formats), settings, and results. Units: metres, frames (at the scene's fps).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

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
};

// A foot: the vertices that touch the floor. ankle is the heel proxy, toe the ball of the foot.
struct Foot {
  int ankle = -1, toe = -1;
};

struct CharacterInfo {
  int root = 0;            // vertex of the root joint (hips)
  std::vector<Foot> feet;  // usually left and right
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
  double floorY = 0.0;  // height of the floor
};

// A user's posture edit: vertex should be at target at frame, fading linearly to nothing
// over fadeIn frames before and fadeOut frames after.
struct PositionEdit {
  int vertex = 0;
  int frame = 0;
  std::array<double, 3> target{0, 0, 0};
  int fadeIn = 10, fadeOut = 10;
  double weight = 0.0;  // 0 means "use Weights::edit"
};

// Energy and constraint weights (the paper's: acceleration 0.2, bone 4, collision 5,
// balance 5, position 0.4; Laplacian deformation 1; the velocity term is ours).
struct Weights {
  // wasm/BENCHMARKS.md: the paper leaves E_L's scale open; 0.05 balances bones and contacts
  double laplacian = 0.05;
  double acceleration = 0.2;
  double velocity = 0.3;  // velocity of the displacement: holds the low-frequency body drift the acceleration term
                          // lets through (eq. 6; see BENCHMARKS.md)
  double bone = 4.0;
  double collision = 5.0;
  double balance = 5.0;
  double position = 0.02;  // morph targets (root layout): weak, scaled with the Laplacian (paper: 0.4 with E_L at 1)
  double edit = 4.0;       // user posture edits: stronger than the morph layout
  double ground = 1.0;     // rows of the fixed ground points in the Laplacian
  double approach = 4.0;   // feet eased into and out of their plants (x fade)
  double contact = 60.0;   // distance of close inter-character pairs, x (1 - d / contactRadius)^2; raised from 40 with
                           // the velocity term, which pulls against contacts (see BENCHMARKS.md)
};

enum class Method { SP, MR };
// How an iteration treats the nonlinear terms (bones, contacts, capsules). LocalGlobal projects
// each onto its target (x_a - x_b -> l n) and keeps one matrix for x, y, z and every iteration,
// factorised once. GaussNewton linearises each along its current direction (n . (x_a - x_b) = l),
// which couples x, y and z, and factorises a new 3n-block system every iteration (the paper's
// formulation, Ho et al. 2010).
enum class Solver { LocalGlobal, GaussNewton };
enum class KeyframeMethod { FrameDecimation, CurveSimplification };

struct Settings {
  Method method = Method::MR;
  // local-global: lower bone error at equal time; Gauss-Newton: lower per iteration (wasm/BENCHMARKS.md)
  Solver solver = Solver::LocalGlobal;
  bool backtracking = true;  // Gauss-Newton: halve steps that raise the objective (off: the paper's plain iteration)
  int anderson = 5;  // local-global: Anderson acceleration over this many past iterates (0: off; see BENCHMARKS.md)
  std::vector<double> scale;                                    // per character, uniform
  std::vector<std::array<double, kSegmentCount>> segmentScale;  // per character, x uniform
  int spIterations = 10;
  int lv0Iterations = 10;
  int lv1Iterations = 5;
  double morphFraction = 0.0;  // share of iterations over which targets morph from the reference (0: scaled at once,
                               // measured best; see BENCHMARKS.md)
  KeyframeMethod keyframeMethod = KeyframeMethod::FrameDecimation;
  int keyframeCount = 0;  // 0: as few as maxGap allows
  int maxGap = 10;        // frames between consecutive keyframes, at most (windows under 10 frames, as the paper)
  // Lv0 of a long take in chunks of about this many keyframes with lv0Overlap keyframes of context on each side
  // (solver/lv0_chunks.h); a take of at most lv0Chunk + 2 lv0Overlap keyframes (20 s at 30 fps) is one problem
  int lv0Chunk = 40;
  int lv0Overlap = 10;
  bool collisions = true;
  bool balance = false;
  bool groundPoints = true;
  bool rotationInvariant = true;  // Laplacian targets follow each neighbourhood's fitted rotation
  bool cleanFootSkate = false;    // plants hold still at their phase's mean (removes the input's own skate); off: they
                                  // follow the scaled input
  bool traceEnergy = false;       // the objective after every iteration (else after the last only)
  Weights weights;
  std::vector<PositionEdit> edits;
  int threads = 1;
  int playhead = 0;  // Lv1 windows are scheduled from here, in playback order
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
