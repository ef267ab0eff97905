// Decoding with libdraco: positions and triangles of a Draco mesh.
#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <new>
#include <string>

#include "pwmesh/draco_baseline.h"

namespace pwmesh::draco_baseline {

Result<DracoDecoded> decodeMesh(const uint8_t* data, size_t size) {
  if (data == nullptr || size == 0) return errorStatus(StatusCode::Truncated, "empty Draco buffer");
  try {
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(data), size);
    const auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
    if (!type.ok()) return errorStatus(StatusCode::Corrupt, "Draco header: " + type.status().error_msg_string());
    if (type.value() != draco::TRIANGULAR_MESH)
      return errorStatus(StatusCode::Unsupported, "the Draco buffer holds a point cloud, not a mesh");

    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) return errorStatus(StatusCode::Corrupt, "Draco decoder: " + decoded.status().error_msg_string());
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();

    const draco::PointAttribute* position = mesh->GetNamedAttribute(draco::GeometryAttribute::POSITION);
    if (position == nullptr || position->num_components() != 3)
      return errorStatus(StatusCode::Corrupt, "the Draco mesh has no 3-component POSITION attribute");

    DracoDecoded out;
    const uint32_t pointCount = mesh->num_points();
    out.positions.resize(size_t{3} * pointCount);
    for (draco::PointIndex p(0); p < pointCount; ++p)
      if (!position->ConvertValue<float>(position->mapped_index(p), 3, &out.positions[size_t{3} * p.value()]))
        return errorStatus(StatusCode::Corrupt, "a Draco position does not convert to float");

    out.indices.resize(size_t{3} * mesh->num_faces());
    for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
      const draco::Mesh::Face& face = mesh->face(f);
      for (int c = 0; c < 3; ++c) {
        const uint32_t point = face[c].value();
        if (point >= pointCount) return errorStatus(StatusCode::Corrupt, "a Draco face refers to a missing point");
        out.indices[size_t{3} * f.value() + c] = point;
      }
    }
    return out;
  } catch (const std::bad_alloc&) {
    return errorStatus(StatusCode::LimitExceeded, "out of memory in the Draco decoder");
  }
}

}  // namespace pwmesh::draco_baseline
