// The few parts of a glTF document the loader reads, found by streaming (SAX)
// passes over the JSON text instead of a parsed tree of the whole document.
//
// Why: a parsed nlohmann::json tree takes 20 to 40 times its text (a
// 21 MB array of empty arrays took 483 MB), so a hostile .gltf could make the
// loader allocate without bound for values it never reads. Here only the kept
// parts become trees (small KeptJson ones, kept_json.h), and only their known
// members: what is skipped costs no tree, however large or deeply nested. The
// parser itself still holds up to about twice the text while it runs (its
// lexer keeps every bracket between two strings or numbers), and one bit per
// nesting level.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "kept_json.h"
#include "pwmesh/status.h"

namespace pwmesh::detail {

// One primitive's extension object, meshes[mesh].primitives[primitive]
// .extensions[name], holding only the members the loader reads: version,
// levels (at most kMaxLevels + 1 entries, each with bufferView, vertexCount,
// triangleCount, byteLength and error) and attributes (at most
// kMaxAttributes + 2 members: POSITION, the stream's, one more). A member that should be a number but is an
// array or object is kept as an empty one, so that it is still refused.
struct FoundExtension {
  uint32_t mesh = 0, primitive = 0;
  KeptJson object;
};

// Every primitive's extension object named `extensionName`, in document order.
// Errors: text that is not JSON, a document that is not an object, a meshes
// member that is not an array, a mesh without a primitives array.
Result<std::vector<FoundExtension>> findExtensionObjects(const char* begin, const char* end, const char* extensionName);

// The elements of the document's top-level array `array` (for example
// "bufferViews") whose indices are in `wanted` (sorted), each an object with
// only `keys` kept. Elements that do not exist or are not objects are absent.
Result<std::map<uint32_t, KeptJson>> findArrayElements(const char* begin, const char* end, const char* array,
                                                       const std::vector<uint32_t>& wanted, const std::vector<std::string>& keys);

// An extension object handed over as its own text, kept as findExtensionObjects
// keeps one. ParseError with `where` if the text is not JSON.
Result<KeptJson> parseExtensionText(const char* begin, const char* end, const std::string& where);

}  // namespace pwmesh::detail
