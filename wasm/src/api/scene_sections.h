// SPDX-License-Identifier: GPL-3.0-or-later
// The scene buffer's optional tagged sections (SCENE_SECTIONS in core/solver/scene-codec.js): RSHP
// the target rigs' rigid shapes, PROP the props, CRAD the capture's own capsule radii. Their codec is
// generated from that declaration (scripts/scene-sections-cpp.mjs -> scene_sections.inc): the field
// order, limits and checks are the declaration's; api/scene_sections.cpp holds only the checks it names.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "api/byte_io.h"
#include "solver/types.h"

namespace duet {

// One section's fields (after its tag and length) into the scene; false for a tag no section has.
bool decodeSceneSection(const std::string& tag, Reader& r, SceneInput& s);
// Every section the scene has, each with its tag and length, in the declaration's order.
void encodeSceneSections(const SceneInput& s, std::vector<uint8_t>& out);

}  // namespace duet
