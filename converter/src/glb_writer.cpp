#include "pwmesh/glb_writer.h"

#include <cassert>
#include <limits>

#include "pwmesh/glb_container.h"
#include "pwmesh/gltf_accessor.h"
#include "gltf_json.h"

namespace pwmesh {
namespace {

void appendLe32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

nlohmann::json& bufferViews(nlohmann::json& document) {
  nlohmann::json& views = document["bufferViews"];
  if (!views.is_array()) views = nlohmann::json::array();
  return views;
}

}  // namespace

GlbBuilder::GlbBuilder(nlohmann::json document) : document_(std::move(document)) {
  if (!document_.is_object()) document_ = nlohmann::json::object();
}

uint64_t GlbBuilder::appendBinary(const uint8_t* data, size_t size, size_t alignment, size_t phase) {
  assert(alignment > 0 && (alignment & (alignment - 1)) == 0 && phase < alignment);
  while (bin_.size() % alignment != phase) bin_.push_back(0);
  const uint64_t offset = bin_.size();
  if (size > 0) bin_.insert(bin_.end(), data, data + size);
  return offset;
}

int GlbBuilder::addBufferView(const uint8_t* data, size_t size, int byteStride, int target, size_t alignment) {
  nlohmann::json view = nlohmann::json::object();
  if (byteStride > 0) view["byteStride"] = byteStride;
  if (target > 0) view["target"] = target;
  return addBufferViewWithJson(std::move(view), data, size, alignment);
}

int GlbBuilder::addBufferView(const std::vector<uint8_t>& bytes, int byteStride, int target, size_t alignment) {
  return addBufferView(bytes.data(), bytes.size(), byteStride, target, alignment);
}

int GlbBuilder::addBufferViewWithJson(nlohmann::json view, const uint8_t* data, size_t size, size_t alignment,
                                      size_t phase) {
  if (!view.is_object()) view = nlohmann::json::object();
  view["buffer"] = 0;
  view["byteOffset"] = appendBinary(data, size, alignment, phase);
  view["byteLength"] = size;
  nlohmann::json& views = bufferViews(document_);
  views.push_back(std::move(view));
  return static_cast<int>(views.size() - 1);
}

int GlbBuilder::addExternalBufferView(const std::string& uri, size_t size) {
  nlohmann::json& views = bufferViews(document_);
  // The buffer index is set in finish(), once it is known whether a BIN chunk comes first.
  views.push_back({{"buffer", 0}, {"byteLength", size}});
  external_.push_back({uri, size, views.size() - 1});
  return static_cast<int>(views.size() - 1);
}

Result<int> GlbBuilder::addAccessor(const AccessorSpec& spec) {
  const int components = componentCountOf(spec.type);
  if (components == 0) return errorStatus(StatusCode::InvalidArgument, "accessor type '" + spec.type + "' is not valid");
  if (spec.count == 0) return errorStatus(StatusCode::InvalidArgument, "accessor count must be at least 1");
  const uint64_t componentSize = uint64_t(componentByteSize(spec.componentType));
  nlohmann::json accessor = nlohmann::json::object();
  if (spec.bufferView >= 0) {
    const nlohmann::json& views = bufferViews(document_);
    if (static_cast<size_t>(spec.bufferView) >= views.size())
      return errorStatus(StatusCode::InvalidArgument, "bufferView " + std::to_string(spec.bufferView) + " does not exist");
    const nlohmann::json& view = views[static_cast<size_t>(spec.bufferView)];
    uint64_t viewOffset = 0, viewLength = 0, stride = 0;
    if (!gltf_json::getOptionalUint(view, "byteOffset", 0, &viewOffset).isOk() ||
        !gltf_json::getUint(view, "byteLength", &viewLength).isOk() ||
        !gltf_json::getOptionalUint(view, "byteStride", 0, &stride).isOk())
      return errorStatus(StatusCode::InvalidArgument, "bufferView " + std::to_string(spec.bufferView) + " is malformed");
    if ((viewOffset + spec.byteOffset) % componentSize != 0 || stride % componentSize != 0)
      return errorStatus(StatusCode::InvalidArgument, "accessor data is not aligned to its component size " +
                                                          std::to_string(componentSize));
    // Matrix columns are padded to 4 bytes; other elements are tightly packed.
    const bool matrix = spec.type.rfind("MAT", 0) == 0;
    const uint64_t rows = matrix ? uint64_t(spec.type[3] - '0') : uint64_t(components);
    const uint64_t elementSize =
        matrix ? rows * ((rows * componentSize + 3) / 4 * 4) : uint64_t(components) * componentSize;
    const uint64_t step = stride != 0 ? stride : elementSize;
    const uint64_t needed = spec.byteOffset + step * (spec.count - 1) + elementSize;
    if (needed > viewLength)
      return errorStatus(StatusCode::InvalidArgument, "accessor needs " + std::to_string(needed) + " bytes but bufferView " +
                                                          std::to_string(spec.bufferView) + " has " +
                                                          std::to_string(viewLength));
    accessor["bufferView"] = spec.bufferView;
    if (spec.byteOffset != 0) accessor["byteOffset"] = spec.byteOffset;
  }
  accessor["componentType"] = static_cast<uint32_t>(spec.componentType);
  if (spec.normalized) accessor["normalized"] = true;
  accessor["count"] = spec.count;
  accessor["type"] = spec.type;
  if (spec.min.is_array()) accessor["min"] = spec.min;
  if (spec.max.is_array()) accessor["max"] = spec.max;
  nlohmann::json& accessors = document_["accessors"];
  if (!accessors.is_array()) accessors = nlohmann::json::array();
  accessors.push_back(std::move(accessor));
  return static_cast<int>(accessors.size() - 1);
}

Result<std::vector<uint8_t>> GlbBuilder::finish() {
  nlohmann::json buffers = nlohmann::json::array();
  // A buffer without uri, first: in a GLB that is the BIN chunk.
  if (!bin_.empty()) buffers.push_back({{"byteLength", bin_.size()}});
  for (const ExternalBuffer& e : external_) {
    document_["bufferViews"][e.view]["buffer"] = buffers.size();
    buffers.push_back({{"uri", e.uri}, {"byteLength", e.size}});
  }
  if (buffers.empty()) document_.erase("buffers");
  else document_["buffers"] = std::move(buffers);
  std::string json;
  try {
    json = document_.dump();
  } catch (const nlohmann::json::exception& e) {
    return errorStatus(StatusCode::InvalidArgument, std::string("cannot serialize the glTF JSON: ") + e.what());
  }
  while (json.size() % 4 != 0) json.push_back(' ');
  const size_t binPadded = (bin_.size() + 3) / 4 * 4;
  const uint64_t total = kGlbHeaderSize + kGlbChunkHeaderSize + json.size() +
                         (bin_.empty() ? 0 : kGlbChunkHeaderSize + binPadded);
  if (total > std::numeric_limits<uint32_t>::max())
    return errorStatus(StatusCode::LimitExceeded, "the GLB would be " + std::to_string(total) +
                                                      " bytes; the format allows at most 4 GiB");
  std::vector<uint8_t> out;
  out.reserve(static_cast<size_t>(total));
  appendLe32(out, kGlbMagic);
  appendLe32(out, kGlbVersion);
  appendLe32(out, static_cast<uint32_t>(total));
  appendLe32(out, static_cast<uint32_t>(json.size()));
  appendLe32(out, kGlbChunkJson);
  out.insert(out.end(), json.begin(), json.end());
  if (!bin_.empty()) {
    appendLe32(out, static_cast<uint32_t>(binPadded));
    appendLe32(out, kGlbChunkBin);
    out.insert(out.end(), bin_.begin(), bin_.end());
    out.resize(static_cast<size_t>(total), 0);
  }
  return out;
}

}  // namespace pwmesh
