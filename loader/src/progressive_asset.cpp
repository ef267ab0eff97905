// ProgressiveAsset: finds the progressive primitives of a glTF document and
// resolves each level's bufferView to a byte range in the .glb, an external
// .bin or a data: URI.
#include <algorithm>
#include <cstdio>
#include <map>
#include <new>

#include "extension_json.h"
#include "glb_container.h"
#include "gltf_json_scan.h"
#include "pwmesh/loader.h"

namespace pwmesh {
namespace {

using Bytes = std::shared_ptr<const std::vector<uint8_t>>;

// A level's bytes if the asset holds all of them.
struct HeldLevel {
  Bytes file;
  size_t offset = 0;
  bool complete = false;
};

// The file's bytes, at most maxBytes of them (an external buffer is read only
// as far as its declared byteLength, however large the file).
Result<std::vector<uint8_t>> readFile(const std::string& path, uint64_t maxBytes = UINT64_MAX) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status(StatusCode::IoError, path + ": cannot open");
  std::vector<uint8_t> bytes;
  bool ok = std::fseek(f, 0, SEEK_END) == 0;
  const long size = ok ? std::ftell(f) : -1;
  ok = ok && size >= 0 && std::fseek(f, 0, SEEK_SET) == 0;
  if (ok) {
    bytes.resize(static_cast<size_t>(std::min<uint64_t>(static_cast<uint64_t>(size), maxBytes)));
    ok = std::fread(bytes.data(), 1, bytes.size(), f) == bytes.size();
  }
  std::fclose(f);
  if (!ok) return Status(StatusCode::IoError, path + ": cannot read");
  return bytes;
}

// A relative uri as a file name: %XX escapes decoded.
std::string uriToPath(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    auto hex = [](char c) { return c >= '0' && c <= '9' ? c - '0' : (c >= 'a' && c <= 'f' ? c - 'a' + 10 : (c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1)); };
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out.push_back(static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2])));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

// findArrayElements wants its indices sorted, once each.
void sortUnique(std::vector<uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

Status parseError(const std::string& where, const std::string& what) { return Status(StatusCode::ParseError, where + ": " + what); }

// Only plain relative references name level files: no scheme or drive (':'),
// no absolute path, no backslash, no ".." segment. A document then cannot make
// the loader (or a client following LevelInfo::uri) read outside its directory.
Status checkRelativeUri(const std::string& uri, const std::string& where) {
  const std::string path = uriToPath(uri);
  bool parent = false;
  for (size_t start = 0; start <= path.size();) {
    size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    parent = parent || path.compare(start, end - start, "..") == 0;
    start = end + 1;
  }
  if (path.empty() || path[0] == '/' || parent || path.find_first_of(std::string(":\\\0", 3)) != std::string::npos)
    return parseError(where, "uri '" + uri + "' is not a relative path inside the asset's directory");
  return Status::ok();
}

struct AssetContents {
  LoaderOptions options;
  std::vector<PrimitiveInfo> primitives;
  std::vector<std::vector<HeldLevel>> held;  // per primitive, per level
};

// Reads the document and resolves every level. `directory` is where external
// buffers are read from, or nullptr not to read them.
class AssetBuilder {
 public:
  AssetBuilder(Bytes bytes, const char* directory, AssetContents& out)
      : bytes_(std::move(bytes)), directory_(directory), out_(out) {}

  Status build() {
    const uint8_t* data = bytes_->data();
    const size_t size = bytes_->size();
    const char* begin = reinterpret_cast<const char*>(data);
    const char* end = begin + size;
    if (detail::looksLikeGlb(data, size)) {
      Result<detail::GlbChunks> chunks = detail::splitGlb(data, size);
      if (!chunks) return chunks.status();
      glb_ = *chunks;
      isGlb_ = true;
      begin = reinterpret_cast<const char*>(glb_.json.data);
      end = begin + glb_.json.size;
    } else if (size >= 3 && data[0] == 0xEF && data[1] == 0xBB && data[2] == 0xBF) {
      begin += 3;  // UTF-8 byte order mark
    }
    // Streaming passes, no document tree (gltf_json_scan.h): the extension
    // objects, then the bufferViews their levels name, then those views' buffers.
    Result<detail::GltfJsonParts> found = detail::findGltfJsonParts(begin, end, kExtensionName);
    if (!found) return found.status();
    std::vector<uint32_t> viewIndices;
    for (const detail::FoundExtension& f : found->extensions) {
      PrimitiveInfo info;
      info.mesh = f.mesh;
      info.primitive = f.primitive;
      PWMESH_RETURN_IF_ERROR(detail::parseExtensionObject(f.object, primitiveName(info), out_.options.limits, info));
      for (const LevelInfo& l : info.levels) viewIndices.push_back(l.bufferView);
      out_.primitives.push_back(std::move(info));
    }
    found->extensions.clear();
    PWMESH_RETURN_IF_ERROR(findViewsAndBuffers(*found, viewIndices));
    for (PrimitiveInfo& info : out_.primitives) {
      const std::string where = primitiveName(info);
      std::vector<HeldLevel> held;
      for (size_t k = 0; k < info.levels.size(); ++k) {
        Result<HeldLevel> h = resolve(info.levels[k], where + ".levels[" + std::to_string(k) + "]");
        if (!h) return h.status();
        held.push_back(*h);
      }
      out_.held.push_back(std::move(held));
    }
    return Status::ok();
  }

 private:
  // Keeps the bufferViews in viewIndices (any order, repeats allowed) and the buffers they name.
  Status findViewsAndBuffers(const detail::GltfJsonParts& parts, std::vector<uint32_t>& viewIndices) {
    if (viewIndices.empty()) return Status::ok();
    sortUnique(viewIndices);
    Result<std::map<uint32_t, detail::KeptJson>> views =
        detail::findArrayElements(parts.bufferViews, viewIndices, {"buffer", "byteOffset", "byteLength"});
    if (!views) return views.status();
    bufferViews_ = std::move(*views);
    std::vector<uint32_t> bufferIndices;
    for (const auto& [index, view] : bufferViews_) {
      const detail::KeptJson* b = view.find("buffer");
      if (b && b->isUnsigned() && b->unsignedValue <= UINT32_MAX) bufferIndices.push_back(static_cast<uint32_t>(b->unsignedValue));
    }
    sortUnique(bufferIndices);
    Result<std::map<uint32_t, detail::KeptJson>> buffers = detail::findArrayElements(parts.buffers, bufferIndices, {"byteLength", "uri"});
    if (!buffers) return buffers.status();
    buffers_ = std::move(*buffers);
    return Status::ok();
  }

  // Finds level's bufferView and buffer, sets its uri and byteOffset, and says
  // whether its bytes are at hand.
  Result<HeldLevel> resolve(LevelInfo& level, const std::string& where) {
    const std::string viewName = "bufferViews[" + std::to_string(level.bufferView) + "]";
    const detail::KeptJson* view = element(bufferViews_, level.bufferView);
    if (!view) return parseError(where, "bufferView " + std::to_string(level.bufferView) + " does not exist");
    Result<std::optional<uint64_t>> bufferIndex = detail::readUnsigned(*view, "buffer", UINT32_MAX, viewName);
    Result<std::optional<uint64_t>> offset = detail::readUnsigned(*view, "byteOffset", UINT64_MAX / 4, viewName);
    Result<std::optional<uint64_t>> length = detail::readUnsigned(*view, "byteLength", UINT64_MAX / 4, viewName);
    for (const auto* r : {&bufferIndex, &offset, &length})
      if (!*r) return r->status();
    if (!*bufferIndex || !*length) return parseError(viewName, "needs buffer and byteLength");
    if (**length != level.byteLength)
      return parseError(where, "byteLength " + std::to_string(level.byteLength) + " differs from " + viewName + "'s " + std::to_string(**length));
    const uint64_t viewOffset = offset->value_or(0);
    const uint32_t b = static_cast<uint32_t>(**bufferIndex);
    const std::string bufferName = "buffers[" + std::to_string(b) + "]";
    const detail::KeptJson* buffer = element(buffers_, b);
    if (!buffer) return parseError(viewName, bufferName + " does not exist");
    Result<std::optional<uint64_t>> bufferLength = detail::readUnsigned(*buffer, "byteLength", UINT64_MAX / 4, bufferName);
    if (!bufferLength) return bufferLength.status();
    if (!*bufferLength || viewOffset + level.byteLength > **bufferLength) return parseError(viewName, "runs past the end of " + bufferName);

    HeldLevel held;
    const detail::KeptJson* uri = buffer->find("uri");
    if (!uri) {
      if (!isGlb_ || !glb_.hasBin || b != 0) return parseError(bufferName, "has no uri and is not a GLB's binary chunk");
      if (**bufferLength > glb_.binLength) return parseError(bufferName, "is longer than the GLB's binary chunk");
      level.uri.clear();
      level.byteOffset = glb_.binOffset + viewOffset;
      held.file = bytes_;
      held.offset = static_cast<size_t>(level.byteOffset);
      held.complete = viewOffset + level.byteLength <= glb_.binAvailable;
      return held;
    }
    if (!uri->isString()) return parseError(bufferName, "uri is not a string");
    const std::string& text = uri->string;
    level.byteOffset = viewOffset;
    if (text.rfind("data:", 0) == 0) {
      level.uri = "data:";
      Result<Bytes> decoded = external(b, text, true, **bufferLength);
      if (!decoded) return decoded.status().withContext(bufferName);
      held.file = *decoded;
    } else {
      PWMESH_RETURN_IF_ERROR(checkRelativeUri(text, bufferName));
      level.uri = text;
      if (!directory_) return held;  // the caller fetches it
      Result<Bytes> file = external(b, text, false, **bufferLength);
      if (!file) return held;  // missing or unreadable: those levels are not at hand
      held.file = *file;
    }
    held.offset = static_cast<size_t>(viewOffset);
    held.complete = held.file && viewOffset + level.byteLength <= held.file->size();
    return held;
  }

  static const detail::KeptJson* element(const std::map<uint32_t, detail::KeptJson>& elements, uint32_t index) {
    const auto it = elements.find(index);
    return it == elements.end() ? nullptr : &it->second;
  }

  static std::string primitiveName(const PrimitiveInfo& info) {
    return "meshes[" + std::to_string(info.mesh) + "].primitives[" + std::to_string(info.primitive) + "].extensions." + kExtensionName;
  }

  // A buffer's bytes from a data: URI or a file next to the document, read once.
  Result<Bytes> external(uint32_t buffer, const std::string& uri, bool isData, uint64_t byteLength) {
    auto cached = cache_.find(buffer);
    if (cached != cache_.end()) {
      if (cached->second.isOk()) return cached->second;
      return cached->second.status();
    }
    Result<std::vector<uint8_t>> bytes = isData ? detail::decodeDataUri(uri) : readFile(std::string(directory_) + uriToPath(uri), byteLength);
    Result<Bytes> result = bytes ? Result<Bytes>(std::make_shared<const std::vector<uint8_t>>(std::move(*bytes)))
                                 : Result<Bytes>(bytes.status());
    cache_.emplace(buffer, result);
    return result;
  }

  Bytes bytes_;
  const char* directory_;
  AssetContents& out_;
  bool isGlb_ = false;
  detail::GlbChunks glb_;
  std::map<uint32_t, detail::KeptJson> bufferViews_, buffers_;  // those the levels name
  std::map<uint32_t, Result<Bytes>> cache_;
};

Status buildAsset(Bytes bytes, const char* directory, AssetContents& out) {
  AssetBuilder builder(std::move(bytes), directory, out);
  return builder.build();
}

}  // namespace

struct ProgressiveAsset::State : AssetContents {};

ProgressiveAsset::ProgressiveAsset(std::unique_ptr<State> state) : state_(std::move(state)) {}
ProgressiveAsset::ProgressiveAsset(ProgressiveAsset&&) noexcept = default;
ProgressiveAsset& ProgressiveAsset::operator=(ProgressiveAsset&&) noexcept = default;
ProgressiveAsset::~ProgressiveAsset() = default;

Result<ProgressiveAsset> ProgressiveAsset::openFile(const std::string& path, const LoaderOptions& options) {
  try {
    Result<std::vector<uint8_t>> bytes = readFile(path);
    if (!bytes) return bytes.status();
    const size_t slash = path.find_last_of("/\\");
    const std::string directory = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
    auto shared = std::make_shared<const std::vector<uint8_t>>(std::move(*bytes));
    auto state = std::make_unique<State>();
    state->options = options;
    PWMESH_RETURN_IF_ERROR(buildAsset(std::move(shared), directory.c_str(), *state).withContext(path));
    return ProgressiveAsset(std::move(state));
  } catch (const std::bad_alloc&) {
    return outOfMemory(path);
  } catch (const std::exception& e) {
    return Status(StatusCode::Internal, path + ": unexpected failure: " + e.what());
  }
}

Result<ProgressiveAsset> ProgressiveAsset::fromBytes(const uint8_t* data, size_t size, const LoaderOptions& options) {
  if (!data && size) return Status(StatusCode::InvalidArgument, "null bytes");
  try {
    auto shared = std::make_shared<const std::vector<uint8_t>>(data, data + size);
    auto state = std::make_unique<State>();
    state->options = options;
    PWMESH_RETURN_IF_ERROR(buildAsset(std::move(shared), nullptr, *state));
    return ProgressiveAsset(std::move(state));
  } catch (const std::bad_alloc&) {
    return outOfMemory();
  } catch (const std::exception& e) {
    return Status(StatusCode::Internal, std::string("unexpected failure: ") + e.what());
  }
}

const std::vector<PrimitiveInfo>& ProgressiveAsset::primitives() const { return state_->primitives; }

Result<ProgressiveMesh> ProgressiveAsset::createMesh(size_t index) const {
  try {
    if (index >= state_->primitives.size())
      return Status(StatusCode::InvalidArgument, "primitive " + std::to_string(index) + " does not exist (" +
                                                     std::to_string(state_->primitives.size()) + " progressive primitives)");
    std::vector<HeldLevel> held = state_->held[index];
    auto source = [held = std::move(held)](uint32_t level) -> ByteSpan {
      if (level >= held.size() || !held[level].complete) return {};
      return {held[level].file->data() + held[level].offset, held[level].file->size() - held[level].offset};
    };
    return ProgressiveMesh::create(state_->primitives[index], state_->options, std::move(source));
  } catch (const std::bad_alloc&) {
    return outOfMemory();
  }
}

ByteSpan ProgressiveAsset::levelBytes(size_t primitiveIndex, uint32_t level) const {
  if (primitiveIndex >= state_->held.size() || level >= state_->held[primitiveIndex].size()) return {};
  const HeldLevel& h = state_->held[primitiveIndex][level];
  if (!h.complete) return {};
  return {h.file->data() + h.offset, static_cast<size_t>(state_->primitives[primitiveIndex].levels[level].byteLength)};
}

Result<uint64_t> glbPrefixSize(const uint8_t* data, size_t size) {
  if (!data || size < detail::kGlbHeaderBytes + detail::kGlbChunkHeaderBytes)
    return Status(StatusCode::Truncated, "glb: need the first 20 bytes");
  if (!detail::looksLikeGlb(data, size)) return Status(StatusCode::ParseError, "glb: bad magic");
  const uint64_t jsonLength = uint64_t(data[12]) | uint64_t(data[13]) << 8 | uint64_t(data[14]) << 16 | uint64_t(data[15]) << 24;
  return detail::kGlbHeaderBytes + detail::kGlbChunkHeaderBytes + jsonLength;
}

}  // namespace pwmesh
