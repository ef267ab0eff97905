// Decoding glTF accessors directly from a GltfSource's JSON and buffer bytes:
// every component type, normalized integers, byteStride, matrix column
// padding, sparse substitution, and accessors without a bufferView (zeros).
// Every offset, length and sparse index is checked before it is read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "pwmesh/gltf_source.h"
#include "pwmesh/mesh.h"
#include "pwmesh/status.h"

namespace pwmesh {

// Accessors without a bufferView are zeros that take no file space, so their
// size is capped (count * components) to keep a tiny file from asking for
// gigabytes.
inline constexpr uint64_t kMaxZeroFilledAccessorValues = uint64_t(1) << 24;

int componentByteSize(ComponentType type);  // 1, 2 or 4
// The components per element of an accessor type: "SCALAR" 1 ... "VEC4" 4,
// "MAT2" 4, "MAT3" 9, "MAT4" 16; 0 for anything else.
int componentCountOf(std::string_view accessorType);

// What a normalized integer stands for, per the glTF spec: c / (2^n - 1) for
// unsigned types, max(c / (2^(n-1) - 1), -1) for signed ones.
float normalizedValue(double raw, ComponentType type);

struct AccessorValues {
  std::string type;  // "SCALAR", "VEC3", "MAT4", ...
  ComponentType componentType = ComponentType::Float;
  bool normalized = false;
  int components = 0;  // per element
  size_t count = 0;    // elements
  // count * components values in element order (matrices column-major, the
  // column padding removed). Raw: integers are exact and not normalized.
  std::vector<double> values;

  double at(size_t element, int component) const {
    return values[element * static_cast<size_t>(components) + static_cast<size_t>(component)];
  }
};

// Decodes document["accessors"][index], sparse substitution included. The
// error message says which accessor or bufferView is wrong; callers prefix the
// file name.
Result<AccessorValues> decodeAccessor(const GltfSource& source, size_t index);

// Checks, without reading any bytes, that every bufferView lies inside its
// buffer and every accessor (and sparse block) inside its bufferView, given
// the byte size of each buffer; and that component types, types and counts
// are valid. Sparse index values are checked by decodeAccessor. The accessors
// in notZeroFilled (those a Draco primitive's data fills) skip the zero-fill
// cap; decodeAccessor still applies it to them.
Status checkGltfLayout(const nlohmann::json& document, const std::vector<uint64_t>& bufferSizes,
                       const std::set<uint64_t>& notZeroFilled = {});

}  // namespace pwmesh
