#include "pwmesh/gltf_passthrough.h"

#include <string>

#include "gltf_json.h"

namespace pwmesh {
namespace {

using gltf_json::Json;

Status invalid(std::string message) { return errorStatus(StatusCode::InvalidArgument, std::move(message)); }

// The checked byte range [offset, offset + length) of buffer `buffer`.
Status bufferRange(const GltfSource& source, const Json& object, const std::string& name, const uint8_t** data,
                   uint64_t* length, uint64_t* offset) {
  uint64_t buffer = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(object, "buffer", &buffer).withContext(name));
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(object, "byteOffset", 0, offset).withContext(name));
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(object, "byteLength", length).withContext(name));
  if (buffer >= source.buffers.size()) return invalid(name + " refers to buffer " + std::to_string(buffer) + ", which does not exist");
  const auto& bytes = source.buffers[static_cast<size_t>(buffer)];
  if (*offset > bytes.size() || *length > bytes.size() - *offset)
    return invalid(name + " runs past the end of buffer " + std::to_string(buffer));
  *data = bytes.data() + *offset;
  return Status::ok();
}

// Re-points a meshopt extension object at its bytes copied into the BIN chunk.
Status copyMeshoptData(const GltfSource& source, GlbBuilder& builder, Json& extension, const std::string& name) {
  const uint8_t* data = nullptr;
  uint64_t length = 0, offset = 0;
  PWMESH_RETURN_IF_ERROR(bufferRange(source, extension, name, &data, &length, &offset));
  extension["buffer"] = 0;
  extension["byteOffset"] = builder.appendBinary(data, static_cast<size_t>(length), 4, static_cast<size_t>(offset % 4));
  return Status::ok();
}

Status remapIndex(Json& object, const char* key, const std::vector<int>& remap, const std::string& name) {
  if (!gltf_json::has(object, key)) return Status::ok();
  uint64_t index = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(object, key, &index).withContext(name));
  if (index >= remap.size()) return invalid(name + " refers to bufferView " + std::to_string(index) + ", which does not exist");
  const int target = remap[static_cast<size_t>(index)];
  if (target < 0) return invalid(name + " refers to bufferView " + std::to_string(index) + ", which was dropped");
  object[key] = target;
  return Status::ok();
}

}  // namespace

nlohmann::json documentWithoutBinary(const GltfSource& source) {
  Json document = source.document;
  if (document.is_object()) {
    document.erase("buffers");
    document.erase("bufferViews");
  }
  return document;
}

Result<std::vector<int>> copyBufferViews(const GltfSource& source, GlbBuilder& builder, const std::vector<bool>& keep) {
  const Json* views = gltf_json::findArray(source.document, "bufferViews");
  std::vector<int> remap(views ? views->size() : 0, -1);
  for (size_t i = 0; i < remap.size(); ++i) {
    if (!keep.empty() && (i >= keep.size() || !keep[i])) continue;
    const std::string name = "bufferView " + std::to_string(i);
    Json view = (*views)[i];
    const uint8_t* data = nullptr;
    uint64_t length = 0, offset = 0;
    PWMESH_RETURN_IF_ERROR(bufferRange(source, view, name, &data, &length, &offset));
    if (gltf_json::has(view, "extensions")) {
      for (const char* meshopt : {"EXT_meshopt_compression", "KHR_meshopt_compression"}) {
        if (gltf_json::has(view.at("extensions"), meshopt))
          PWMESH_RETURN_IF_ERROR(copyMeshoptData(source, builder, view["extensions"][meshopt], name + " " + meshopt));
      }
    }
    remap[i] = builder.addBufferViewWithJson(std::move(view), data, static_cast<size_t>(length), 4,
                                             static_cast<size_t>(offset % 4));
  }
  return remap;
}

Status remapBufferViewReferences(nlohmann::json& document, const std::vector<int>& remap) {
  if (gltf_json::findArray(document, "accessors")) {
    Json& accessors = document["accessors"];
    for (size_t i = 0; i < accessors.size(); ++i) {
      const std::string name = "accessor " + std::to_string(i);
      Json& accessor = accessors[i];
      PWMESH_RETURN_IF_ERROR(remapIndex(accessor, "bufferView", remap, name));
      if (gltf_json::has(accessor, "sparse")) {
        Json& sparse = accessor["sparse"];
        if (gltf_json::has(sparse, "indices"))
          PWMESH_RETURN_IF_ERROR(remapIndex(sparse["indices"], "bufferView", remap, name + " sparse indices"));
        if (gltf_json::has(sparse, "values"))
          PWMESH_RETURN_IF_ERROR(remapIndex(sparse["values"], "bufferView", remap, name + " sparse values"));
      }
    }
  }
  if (gltf_json::findArray(document, "images")) {
    Json& images = document["images"];
    for (size_t i = 0; i < images.size(); ++i)
      PWMESH_RETURN_IF_ERROR(remapIndex(images[i], "bufferView", remap, "image " + std::to_string(i)));
  }
  if (gltf_json::findArray(document, "meshes")) {
    for (Json& mesh : document["meshes"]) {
      if (!gltf_json::findArray(mesh, "primitives")) continue;
      for (Json& primitive : mesh["primitives"]) {
        if (!gltf_json::has(primitive, "extensions") ||
            !gltf_json::has(primitive["extensions"], "KHR_draco_mesh_compression"))
          continue;
        PWMESH_RETURN_IF_ERROR(remapIndex(primitive["extensions"]["KHR_draco_mesh_compression"], "bufferView", remap,
                                          "KHR_draco_mesh_compression"));
      }
    }
  }
  return Status::ok();
}

Status embedImages(const GltfSource& source, GlbBuilder& builder) {
  if (!gltf_json::findArray(builder.document(), "images")) return Status::ok();
  Json& images = builder.document()["images"];
  if (images.size() != source.images.size())
    return invalid("the document has " + std::to_string(images.size()) + " images but the source holds " +
                   std::to_string(source.images.size()));
  for (size_t i = 0; i < images.size(); ++i) {
    Json& image = images[i];
    if (!gltf_json::has(image, "uri")) continue;
    const GltfImage& bytes = source.images[i];
    if (bytes.mimeType.empty())
      return errorStatus(StatusCode::Unsupported,
                         "image " + std::to_string(i) + " has an unknown format; cannot embed it without a mimeType");
    if (bytes.bytes.empty()) return invalid("image " + std::to_string(i) + " has no bytes");
    image.erase("uri");
    image["bufferView"] = builder.addBufferView(bytes.bytes);
    image["mimeType"] = bytes.mimeType;
  }
  return Status::ok();
}

Result<std::vector<uint8_t>> rewriteAsGlb(const GltfSource& source) {
  try {
    GlbBuilder builder(documentWithoutBinary(source));
    Result<std::vector<int>> remap = copyBufferViews(source, builder);
    if (!remap) return remap.status();
    PWMESH_RETURN_IF_ERROR(remapBufferViewReferences(builder.document(), *remap));
    PWMESH_RETURN_IF_ERROR(embedImages(source, builder));
    return builder.finish();
  } catch (const nlohmann::json::exception& e) {
    // Only a hand-built, malformed document gets here; readGltf checks its own.
    return invalid(std::string("malformed glTF JSON: ") + e.what());
  }
}

}  // namespace pwmesh
