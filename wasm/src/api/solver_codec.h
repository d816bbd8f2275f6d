// Duet - how a scene, settings and results cross the engine boundary (WASM heap or the
// native CLI's files). One format serves both engines, so they get the same bytes.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Scene: the layout is declared once in core/solver/scene-codec.js (SCENE_LAYOUT; the test
// tests/cross/scene-codec.test.js holds both codecs to it). In short (little endian):
//   "DUETSCN2", i32 frames, vertices, characters, bones; f64 fps, floorY;
//   f64 positions[frames*vertices*3] (metres); i32 vertexCharacter[vertices];
//   per bone: i32 a, b, character, segment; f64 radius, mass, lengthScale (Bone, types.h);
//   ("DUETSCN1", without lengthScale, is still read: lengthScale 1)
//   per character: i32 root, feet; per foot: i32 ankle, toe.
//   then optional sections, each char[4] tag, i32 byte length, its bytes, in any order (an unknown
//   tag is an error): "RSHP" the target rigs' rigid shapes (SceneInput::shapeClusters); "PROP" the
//   props: i32 props; per prop i32 character, fixed, scaleWith, points, i32 vertex[points], i32 planes,
//   f64 (a_x, a_y, a_z, b)[planes] its hull (none: its box) (Prop, types.h; the props' characters
//   follow the bodies'); "CRAD" the capture's own capsule radii: i32 bones, f64 radius[bones]
//   (Bone::captureRadius; written only where a rig changed a radius).
// Settings: text, one "key=value" a line (see parseSettings for the keys); unknown keys and
//   bad values are errors that name the key.
// Report: JSON (keyframes, windows, per-iteration stats, timing, metrics of the result and of
//   the naive retarget).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "solver/metrics.h"
#include "solver/retarget.h"
#include "solver/types.h"

namespace duet {

SceneInput decodeScene(const uint8_t* bytes, size_t size);  // throws std::invalid_argument
std::vector<uint8_t> encodeScene(const SceneInput& scene);
Settings parseSettings(const std::string& text, int characters);  // throws std::invalid_argument

// The settings of a scene with props: the text names the bodies only (scale, segmentScale); each
// prop then takes its scaleWith character's uniform scale (a fixed prop and one without: 1).
Settings parseSettings(const std::string& text, const SceneInput& scene);

std::string reportJson(const RetargetResult& result, const Metrics& metrics, const Metrics& naive,
                       const Preprocessed& pre, const Settings& settings);

}  // namespace duet
