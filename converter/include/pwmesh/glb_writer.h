// GlbBuilder: assembles a self-contained GLB from a glTF JSON document
// (nlohmann::json) and one BIN chunk that it owns.
//
// Output is deterministic: nlohmann::json orders object keys, the BIN chunk is
// laid out in call order, padding is fixed (spaces after the JSON, zeros in the
// BIN chunk) and nothing time- or host-dependent is written.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pwmesh/mesh.h"
#include "pwmesh/status.h"

namespace pwmesh {

// bufferView.target values.
inline constexpr int kTargetArrayBuffer = 34962;
inline constexpr int kTargetElementArrayBuffer = 34963;

struct AccessorSpec {
  int bufferView = -1;  // -1: no bufferView (zeros, or sparse only)
  uint64_t byteOffset = 0;
  ComponentType componentType = ComponentType::Float;
  bool normalized = false;
  uint64_t count = 0;
  std::string type = "SCALAR";  // "SCALAR", "VEC2", ..., "MAT4"
  nlohmann::json min;  // written only when set (an array)
  nlohmann::json max;
};

class GlbBuilder {
 public:
  // The document is taken as it is; finish() replaces its "buffers" with the
  // single BIN buffer, so every bufferView must point at buffer 0.
  explicit GlbBuilder(nlohmann::json document = nlohmann::json::object());

  nlohmann::json& document() { return document_; }
  const nlohmann::json& document() const { return document_; }
  const std::vector<uint8_t>& binary() const { return bin_; }

  // Appends bytes to the BIN chunk at the first offset with
  // offset % alignment == phase (zero-filled gap), and returns that offset.
  // alignment must be a power of two; phase < alignment.
  uint64_t appendBinary(const uint8_t* data, size_t size, size_t alignment = 4, size_t phase = 0);

  // Appends the bytes and a new bufferView {buffer 0, byteOffset, byteLength,
  // byteStride if > 0, target if > 0}; returns its index. alignment should be
  // at least the component size of the accessors that will use it (4 is safe).
  int addBufferView(const uint8_t* data, size_t size, int byteStride = 0, int target = 0, size_t alignment = 4);
  int addBufferView(const std::vector<uint8_t>& bytes, int byteStride = 0, int target = 0, size_t alignment = 4);

  // Appends the bytes and the given bufferView JSON, of which only "buffer",
  // "byteOffset" and "byteLength" are set here; name, byteStride, target,
  // extras and extensions are kept as they are. Returns its index.
  int addBufferViewWithJson(nlohmann::json view, const uint8_t* data, size_t size, size_t alignment = 4,
                            size_t phase = 0);

  // A bufferView covering the whole of a new buffer that lives outside the GLB,
  // in a file at `uri` (relative to the GLB) holding `size` bytes; the caller
  // writes that file. Returns the view's index. finish() lists such buffers
  // after the BIN chunk's, in call order.
  int addExternalBufferView(const std::string& uri, size_t size);

  // Appends an accessor and returns its index. Checks that the bufferView
  // exists, that the data lies inside it and that the start of the data and
  // the byteStride are multiples of the component size.
  Result<int> addAccessor(const AccessorSpec& spec);

  // The GLB file: header, JSON chunk padded with spaces, BIN chunk (if any
  // bytes were added) padded with zeros. Sets document()["buffers"] to the BIN
  // buffer (when there is binary data) followed by the external buffers, or
  // removes it when there are none.
  Result<std::vector<uint8_t>> finish();

 private:
  nlohmann::json document_;
  std::vector<uint8_t> bin_;
  struct ExternalBuffer {
    std::string uri;
    size_t size = 0;
    size_t view = 0;  // the bufferView that covers it
  };
  std::vector<ExternalBuffer> external_;
};

}  // namespace pwmesh
