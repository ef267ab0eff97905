// Reading the EXT_mesh_progressive_wavelet object of a primitive, and the
// few other glTF JSON values the loader needs, from the parts of the JSON
// that gltf_json_scan.h keeps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "kept_json.h"
#include "pwmesh/codec/format.h"
#include "pwmesh/loader.h"

namespace pwmesh::detail {

// The most attributes an extension object may name: POSITION and the at most
// kMaxAttributes a stream codes. The scanner (gltf_json_scan.cpp) keeps one
// past this and kMaxLevels, so that going over either shows.
constexpr size_t kMaxExtensionAttributes = codec::kMaxAttributes + 1;

// Fills version, levels (all but uri and byteOffset) and attributes from the
// extension object. `where` names the object in messages, e.g.
// "meshes[0].primitives[1].extensions.EXT_mesh_progressive_wavelet". For an
// unknown version only `version` is filled: its levels may mean anything.
Status parseExtensionObject(const KeptJson& object, const std::string& where, const DecodeLimits& limits, PrimitiveInfo& out);

// object[key] as an unsigned integer that fits in `max`; nullopt if absent.
// An error if present but not such a number.
Result<std::optional<uint64_t>> readUnsigned(const KeptJson& object, const char* key, uint64_t max, const std::string& where);

}  // namespace pwmesh::detail
