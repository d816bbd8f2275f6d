// SPDX-License-Identifier: GPL-3.0-or-later
// The scene buffer's optional tagged sections (SCENE_SECTIONS in core/solver/scene-codec.js): RSHP
// the target rigs' rigid shapes, PROP the props, CRAD the capture's own capsule radii. Each decoder
// reads a section's fields (after its tag and length) into the scene; each encoder writes its tag,
// length and fields. The field order and limits are the layout's (generated scene_layout.h).
#pragma once

#include <cstdint>
#include <vector>

#include "api/byte_io.h"
#include "solver/types.h"

namespace duet {

void decodeShapeClusters(Reader& r, SceneInput& s);
void encodeShapeClusters(const SceneInput& s, std::vector<uint8_t>& out);
void decodeProps(Reader& r, SceneInput& s);
void encodeProps(const SceneInput& s, std::vector<uint8_t>& out);
void decodeCaptureRadii(Reader& r, SceneInput& s);
void encodeCaptureRadii(const SceneInput& s, std::vector<uint8_t>& out);

}  // namespace duet
