// The few parts of a glTF document the loader reads, found by one streaming
// (SAX) pass over the JSON text instead of a parsed tree of the whole document,
// then one over each of the bufferViews and buffers arrays' text.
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

// A span of the JSON text; empty (null) if absent.
struct TextRange {
  const char* begin = nullptr;
  const char* end = nullptr;
};

// What one pass over a document finds: every primitive's extension object
// named `extensionName`, in document order, and the text of the top-level
// bufferViews and buffers arrays (empty if absent or not arrays), so that the
// elements the levels name can be read from those alone.
struct GltfJsonParts {
  std::vector<FoundExtension> extensions;
  TextRange bufferViews, buffers;
};

// Errors: text that is not JSON, a document that is not an object, a meshes
// member that is not an array, a mesh without a primitives array.
Result<GltfJsonParts> findGltfJsonParts(const char* begin, const char* end, const char* extensionName);

// The elements of one array's text (a TextRange of GltfJsonParts) whose
// indices are in `wanted` (sorted), each an object with only `keys` kept.
// Elements that do not exist or are not objects are absent.
Result<std::map<uint32_t, KeptJson>> findArrayElements(TextRange array, const std::vector<uint32_t>& wanted, const std::vector<std::string>& keys);

// An extension object handed over as its own text, kept as findGltfJsonParts
// keeps one. ParseError with `where` if the text is not JSON.
Result<KeptJson> parseExtensionText(const char* begin, const char* end, const std::string& where);

}  // namespace pwmesh::detail
