// readGltf: glTF 2.0 (.gltf with external or data-URI resources, and .glb)
// into the mesh model, keeping the whole source document in a GltfSource.
//
// Division of labour:
//  * nlohmann parses the JSON we keep (GltfSource::document) and everything
//    about geometry is decoded from it and the buffer bytes (gltf_accessor.h);
//  * tinygltf parses the same JSON as a second opinion and resolves buffers
//    (GLB BIN chunk, data URIs, external files, percent-decoded URIs) and image
//    bytes. Its image loader is replaced by one that only keeps the encoded
//    bytes, and its file system callbacks by ours (size limit, no shell
//    expansion of paths).
// tinygltf checks neither extensionsRequired nor most ranges, and reads image
// bufferViews without checking them, so those checks run before it does.
//
// Required extensions: KHR_mesh_quantization is decoded (its wider accessor
// types are ordinary accessors to us), and so is KHR_draco_mesh_compression
// (draco_primitive_decoder.h; optional or required, the Draco data is what a
// Draco primitive is read from). Extensions that do not change how geometry is
// stored (KHR_texture_transform, KHR_materials_*, texture formats, lights, GPU
// instancing) are kept untouched and stay required in the output. Geometry
// compression we do not decode (meshopt) and anything unknown is an
// Unsupported error when required. When such an extension is only optional,
// the uncompressed fallback is read and a warning says so.
#include <tiny_gltf.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "draco_primitive_decoder.h"
#include "gltf_json.h"
#include "pwmesh/file_io.h"
#include "pwmesh/glb_container.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/scene_reader.h"

namespace pwmesh {
namespace {

using gltf_json::Json;

// tinygltf takes buffer lengths as unsigned int; 2 GiB keeps us well inside.
constexpr size_t kMaxGltfFileBytes = size_t(1) << 31;
// Decoded floats across all primitives: accessors may be shared, so a small
// file could otherwise ask for far more memory than its size suggests.
constexpr uint64_t kMaxDecodedValues = uint64_t(1) << 28;

Status parseError(std::string message) { return errorStatus(StatusCode::ParseError, std::move(message)); }

// tinygltf's messages are multi-line; our errors are one line.
std::string oneLine(const std::string& text) {
  std::string out;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (!line.empty()) {
      if (!out.empty()) out += "; ";
      out += line;
    }
    start = end + 1;
  }
  return out;
}

// ---- required extensions ----------------------------------------------------

bool startsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

bool isMeshoptExtension(std::string_view name) {
  return name == "EXT_meshopt_compression" || name == "KHR_meshopt_compression";
}

// Required extensions whose data pwmesh either decodes or can copy through
// untouched because they do not change how vertices and indices are stored.
bool isHandledRequiredExtension(std::string_view name) {
  return name == "KHR_mesh_quantization" || name == kDracoExtension || name == "KHR_texture_transform" ||
         startsWith(name, "KHR_materials_") ||
         name == "KHR_texture_basisu" || name == "EXT_texture_webp" || name == "EXT_texture_avif" ||
         name == "KHR_lights_punctual" || name == "EXT_mesh_gpu_instancing" ||
         name == "EXT_mesh_progressive_wavelet";  // pwmesh's own: info and decode read its levels
}

Status checkRequiredExtensions(const Json& document) {
  if (!gltf_json::has(document, "extensionsRequired")) return Status::ok();
  const Json& required = document.at("extensionsRequired");
  if (!required.is_array()) return parseError("'extensionsRequired' must be an array");
  for (const Json& entry : required) {
    if (!entry.is_string()) return parseError("'extensionsRequired' must hold strings");
    const std::string name = entry.get<std::string>();
    if (isMeshoptExtension(name))
      return errorStatus(StatusCode::Unsupported, name + " is not supported; decode it first (e.g. gltfpack -noq)");
    if (!isHandledRequiredExtension(name))
      return errorStatus(StatusCode::Unsupported, "required extension " + name + " is not supported by pwmesh");
  }
  return Status::ok();
}

// ---- document structure checked before tinygltf sees it ---------------------

Status checkTopLevel(const Json& document) {
  if (!document.is_object()) return parseError("the glTF JSON is not an object");
  if (!gltf_json::has(document, "asset") || !document.at("asset").is_object())
    return parseError("'asset' is missing");
  std::string version;
  PWMESH_RETURN_IF_ERROR(gltf_json::getString(document.at("asset"), "version", &version).withContext("asset"));
  if (!startsWith(version, "2."))
    return errorStatus(StatusCode::UnsupportedVersion, "glTF version " + version + " is not supported (only 2.x)");
  for (const char* key : {"accessors", "bufferViews", "buffers", "images", "meshes", "nodes", "materials"})
    if (gltf_json::has(document, key) && !document.at(key).is_array())
      return parseError(std::string("'") + key + "' must be an array");
  return Status::ok();
}

// The accessors whose values a KHR_draco_mesh_compression primitive decodes
// from its bufferView (the indices, and each attribute the extension names):
// they have no bufferView but are not zeros, so the zero-fill cap is not theirs.
std::set<uint64_t> dracoFilledAccessors(const Json& document) {
  std::set<uint64_t> out;
  gltf_json::forEachPrimitive(document, [&](int, int, const Json& primitive) {
    const Json* draco = dracoExtensionOf(primitive);
    if (!draco) return;
    uint64_t index = 0;
    if (gltf_json::has(primitive, "indices") && gltf_json::asUint(primitive.at("indices"), &index)) out.insert(index);
    if (!gltf_json::has(*draco, "attributes") || !draco->at("attributes").is_object() || !gltf_json::has(primitive, "attributes"))
      return;
    const Json& attributes = primitive.at("attributes");
    for (const auto& [semantic, id] : draco->at("attributes").items())
      if (gltf_json::has(attributes, semantic.c_str()) && gltf_json::asUint(attributes.at(semantic), &index)) out.insert(index);
  });
  return out;
}

// The declared byteLength of every buffer, checked against what can back it.
Status declaredBufferSizes(const Json& document, const GlbChunks* glb, std::vector<uint64_t>* sizes) {
  const size_t count = gltf_json::arraySize(document, "buffers");
  for (size_t i = 0; i < count; ++i) {
    const std::string name = "buffer " + std::to_string(i);
    const Json& buffer = document.at("buffers")[i];
    if (!buffer.is_object()) return parseError(name + " is not an object");
    uint64_t byteLength = 0;
    PWMESH_RETURN_IF_ERROR(gltf_json::getUint(buffer, "byteLength", &byteLength).withContext(name));
    if (byteLength == 0) return parseError(name + " has byteLength 0");
    if (gltf_json::has(buffer, "uri")) {
      if (!buffer.at("uri").is_string()) return parseError(name + ": 'uri' must be a string");
    } else if (glb != nullptr && i == 0) {
      if (glb->bin == nullptr) return parseError(name + " refers to the GLB BIN chunk, but there is none");
      if (byteLength > glb->binSize)
        return errorStatus(StatusCode::Truncated, name + " is " + std::to_string(byteLength) +
                                                      " bytes but the GLB BIN chunk has only " +
                                                      std::to_string(glb->binSize));
    } else {
      // A uri-less buffer that is not the BIN chunk is a placeholder whose
      // bytes some extension (e.g. meshopt) produces.
      return errorStatus(StatusCode::Unsupported, name + " has no uri and is not the GLB BIN chunk");
    }
    sizes->push_back(byteLength);
  }
  return Status::ok();
}

// ---- tinygltf callbacks -------------------------------------------------------

struct ImageCapture {
  std::vector<GltfImage> images;
  std::vector<bool> loaded;
};

// The "image loader": keeps the encoded bytes and decodes nothing. Images that
// live in a bufferView are taken from the buffers afterwards.
bool captureImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                  const unsigned char* bytes, int size, void* user) {
  auto* capture = static_cast<ImageCapture*>(user);
  if (image->bufferView >= 0) return true;
  if (index < 0 || static_cast<size_t>(index) >= capture->images.size() || size < 0) {
    if (err) *err += "image index " + std::to_string(index) + " out of range\n";
    return false;
  }
  GltfImage& out = capture->images[static_cast<size_t>(index)];
  out.bytes.assign(bytes, bytes + size);
  out.mimeType = image->mimeType;  // tinygltf fills it in from a data URI
  capture->loaded[static_cast<size_t>(index)] = true;
  return true;
}

bool fileExists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

// tinygltf's default runs wordexp-style expansion on URIs; a URI is a path.
std::string expandFilePath(const std::string& path, void*) { return path; }

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  Result<std::vector<uint8_t>> bytes = readFileBytes(path, kMaxGltfFileBytes);
  if (!bytes) {
    if (err) *err += bytes.status().message();
    return false;
  }
  *out = std::move(bytes).value();
  return true;
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "pwmesh does not write files through tinygltf";
  return false;
}

// ---- images -------------------------------------------------------------------

std::string sniffMimeType(const std::vector<uint8_t>& b) {
  auto starts = [&](std::initializer_list<uint8_t> magic, size_t at = 0) {
    if (b.size() < at + magic.size()) return false;
    return std::equal(magic.begin(), magic.end(), b.begin() + static_cast<std::ptrdiff_t>(at));
  };
  if (starts({0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A})) return "image/png";
  if (starts({0xFF, 0xD8, 0xFF})) return "image/jpeg";
  if (starts({'R', 'I', 'F', 'F'}) && starts({'W', 'E', 'B', 'P'}, 8)) return "image/webp";
  if (starts({0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB})) return "image/ktx2";
  if (starts({'f', 't', 'y', 'p', 'a', 'v', 'i', 'f'}, 4)) return "image/avif";
  return {};
}

std::string mimeTypeFromExtension(const std::string& uri) {
  std::string ext = std::filesystem::path(uri).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".webp") return "image/webp";
  if (ext == ".ktx2") return "image/ktx2";
  if (ext == ".avif") return "image/avif";
  return {};
}

Status collectImages(const Json& document, ImageCapture& capture, GltfSource* source) {
  const size_t count = gltf_json::arraySize(document, "images");
  source->images.resize(count);
  for (size_t i = 0; i < count; ++i) {
    const std::string name = "image " + std::to_string(i);
    const Json& image = document.at("images")[i];
    GltfImage& out = source->images[i];
    if (gltf_json::has(image, "bufferView")) {
      // The layout check has already proven the view and its buffer valid.
      uint64_t viewIndex = 0, buffer = 0, offset = 0, length = 0;
      PWMESH_RETURN_IF_ERROR(gltf_json::getUint(image, "bufferView", &viewIndex));
      const Json& view = document.at("bufferViews")[static_cast<size_t>(viewIndex)];
      PWMESH_RETURN_IF_ERROR(gltf_json::getUint(view, "buffer", &buffer));
      PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(view, "byteOffset", 0, &offset));
      PWMESH_RETURN_IF_ERROR(gltf_json::getUint(view, "byteLength", &length));
      const auto& bytes = source->buffers[static_cast<size_t>(buffer)];
      out.bytes.assign(bytes.begin() + static_cast<std::ptrdiff_t>(offset),
                       bytes.begin() + static_cast<std::ptrdiff_t>(offset + length));
    } else {
      if (!gltf_json::has(image, "uri") || !image.at("uri").is_string())
        return parseError(name + " has neither a bufferView nor a uri");
      if (!capture.loaded[i])
        return errorStatus(StatusCode::IoError, name + ": cannot read '" + image.at("uri").get<std::string>() + "'");
      out = std::move(capture.images[i]);
    }
    std::string declared;
    if (gltf_json::has(image, "mimeType") && image.at("mimeType").is_string()) declared = image.at("mimeType").get<std::string>();
    if (!declared.empty()) out.mimeType = declared;
    if (out.mimeType.empty()) out.mimeType = sniffMimeType(out.bytes);
    if (out.mimeType.empty() && gltf_json::has(image, "uri")) out.mimeType = mimeTypeFromExtension(image.at("uri").get<std::string>());
  }
  return Status::ok();
}

// ---- primitives ---------------------------------------------------------------

const char* modeName(uint64_t mode) {
  static const char* const kNames[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP",
                                       "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"};
  return mode < 7 ? kNames[mode] : "?";
}

// Strips and fans become lists with the winding the spec gives each triangle
// (strip: {v_i, v_i+1+i%2, v_i+2-i%2}; fan: {v_i+1, v_i+2, v_0}). Their
// degenerate triangles, the usual strip stitching, render nothing and are
// dropped; a list's triangles are kept exactly as they are.
std::vector<uint32_t> toTriangleList(const std::vector<uint32_t>& v, uint64_t mode) {
  std::vector<uint32_t> out;
  auto add = [&out](uint32_t a, uint32_t b, uint32_t c) {
    if (a == b || b == c || a == c) return;
    out.insert(out.end(), {a, b, c});
  };
  if (mode == 4) {
    out.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 3 * 3));
  } else if (mode == 5) {
    for (size_t i = 0; i + 2 < v.size(); ++i) add(v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]);
  } else if (mode == 6) {
    for (size_t i = 0; i + 2 < v.size(); ++i) add(v[i + 1], v[i + 2], v[0]);
  }
  return out;
}

struct PrimitiveReader {
  const GltfSource& source;
  uint64_t decodedValues = 0;

  Status charge(size_t values, const std::string& name) {
    decodedValues += values;
    if (decodedValues > kMaxDecodedValues)
      return errorStatus(StatusCode::LimitExceeded, name + ": the meshes decode to more than " +
                                                        std::to_string(kMaxDecodedValues) + " values");
    return Status::ok();
  }

  Result<AccessorValues> decode(const Json& attributes, const std::string& key, const std::string& name) {
    uint64_t index = 0;
    PWMESH_RETURN_IF_ERROR(gltf_json::getUint(attributes, key.c_str(), &index).withContext(name));
    Result<AccessorValues> values = decodeAccessor(source, static_cast<size_t>(index));
    if (!values) return values.status().withContext(name + " " + key);
    PWMESH_RETURN_IF_ERROR(charge(values->values.size(), name));
    return values;
  }

  // A Draco primitive's attribute: from the Draco data when the extension
  // names it, else from its (uncompressed) accessor.
  Result<AccessorValues> attributeValues(const Json& attributes, const std::string& semantic, DracoPrimitive* draco,
                                         const std::string& name) {
    if (draco) {
      auto it = draco->attributes.find(semantic);
      if (it != draco->attributes.end()) return std::move(it->second);
    }
    return decode(attributes, semantic, name);
  }

  Result<DracoPrimitive> decodeDraco(const Json& json, const std::string& name, std::vector<std::string>* warnings) {
    Result<DracoPrimitive> draco = decodeDracoPrimitive(source, json);
    if (!draco) return draco.status().withContext(name + ": " + kDracoExtension);
    size_t values = draco->indices.size();
    for (const auto& [semantic, attribute] : draco->attributes) values += attribute.values.size();
    PWMESH_RETURN_IF_ERROR(charge(values, name));
    for (const std::string& w : draco->warnings) warnings->push_back(name + ": " + kDracoExtension + ": " + w);
    return draco;
  }

  // Reads one primitive. Leaves *passReason set (and *out untouched) when the
  // primitive is valid but not something Scene::primitives holds.
  Status read(const Json& json, int mesh, int primitive, Primitive* out, std::string* passReason,
              std::vector<std::string>* warnings) {
    const std::string name = "mesh " + std::to_string(mesh) + " primitive " + std::to_string(primitive);
    if (!json.is_object()) return parseError(name + " is not an object");
    uint64_t mode = 4;
    PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(json, "mode", 4, &mode).withContext(name));
    if (mode > 6) return parseError(name + ": mode " + std::to_string(mode) + " is not a glTF primitive mode");
    if (!gltf_json::has(json, "attributes") || !json.at("attributes").is_object())
      return parseError(name + " has no 'attributes' object");
    const Json& attributes = json.at("attributes");
    if (!attributes.contains("POSITION")) {
      *passReason = "it has no POSITION attribute";
      return Status::ok();
    }
    const bool morphed = gltf_json::has(json, "targets") && json.at("targets").is_array() && !json.at("targets").empty();
    std::optional<DracoPrimitive> draco;
    if (dracoExtensionOf(json)) {
      // Draco point clouds, strips and morphed meshes are copied through as
      // they are, compressed.
      if (mode != 4 || morphed) {
        *passReason = std::string(kDracoExtension) + " with " + (morphed ? "morph targets" : "mode " + std::to_string(mode));
        return Status::ok();
      }
      Result<DracoPrimitive> decoded = decodeDraco(json, name, warnings);
      if (!decoded) return decoded.status();
      draco = std::move(*decoded);
    }
    DracoPrimitive* dracoData = draco ? &*draco : nullptr;

    // Positions and indices are checked for every primitive, passed through or not.
    Result<AccessorValues> positions = attributeValues(attributes, "POSITION", dracoData, name);
    if (!positions) return positions.status();
    if (positions->type != "VEC3") return parseError(name + ": POSITION is " + positions->type + ", not VEC3");
    const size_t vertexCount = positions->count;
    std::vector<uint32_t> indices;
    const bool indexed = gltf_json::has(json, "indices") || draco;
    if (draco) {
      if (vertexCount != draco->pointCount)
        return parseError(name + ": POSITION has " + std::to_string(vertexCount) + " elements but the Draco data has " +
                          std::to_string(draco->pointCount) + " points");
      indices = std::move(draco->indices);
    } else if (indexed) {
      Result<AccessorValues> values = decode(json, "indices", name);
      if (!values) return values.status();
      if (values->type != "SCALAR" || values->normalized ||
          (values->componentType != ComponentType::UInt8 && values->componentType != ComponentType::UInt16 &&
           values->componentType != ComponentType::UInt32))
        return parseError(name + ": indices must be an unnormalized unsigned integer SCALAR accessor");
      indices.reserve(values->values.size());
      for (size_t i = 0; i < values->values.size(); ++i) {
        const double index = values->values[i];
        if (index >= static_cast<double>(vertexCount))
          return parseError(name + ": index " + std::to_string(static_cast<uint64_t>(index)) + " at position " +
                            std::to_string(i) + " is out of range (POSITION has " + std::to_string(vertexCount) +
                            " vertices)");
        indices.push_back(static_cast<uint32_t>(index));
      }
    }

    if (mode < 4) {
      *passReason = "mode " + std::to_string(mode) + " (" + modeName(mode) + ") is not a triangle mode";
      return Status::ok();
    }
    if (morphed) {
      *passReason = "it has morph targets";
      return Status::ok();
    }

    Primitive result;
    result.mesh = mesh;
    result.primitive = primitive;
    result.sourceMode = static_cast<int>(mode);
    result.sourceIndexed = indexed;
    result.positions.reserve(positions->values.size());
    for (double v : positions->values)
      result.positions.push_back(positions->normalized ? normalizedValue(v, positions->componentType)
                                                       : static_cast<float>(v));
    // nlohmann::json keeps object keys sorted, so attributes arrive sorted by
    // semantic (the source's key order is not recorded by either parser).
    for (const auto& [semantic, unused] : attributes.items()) {
      (void)unused;
      if (semantic == "POSITION") continue;
      Result<AccessorValues> values = attributeValues(attributes, semantic, dracoData, name);
      if (!values) return values.status();
      if (values->components > 4 || values->type.rfind("MAT", 0) == 0) {
        *passReason = "attribute " + semantic + " has type " + values->type;
        return Status::ok();
      }
      if (values->count != vertexCount)
        return parseError(name + ": attribute " + semantic + " has " + std::to_string(values->count) +
                          " elements but POSITION has " + std::to_string(vertexCount));
      VertexAttribute attribute;
      attribute.name = semantic;
      attribute.components = values->components;
      attribute.sourceType = values->componentType;
      attribute.normalized = values->normalized;
      attribute.values.reserve(values->values.size());
      for (double v : values->values)
        attribute.values.push_back(values->normalized ? normalizedValue(v, values->componentType)
                                                      : static_cast<float>(v));
      result.attributes.push_back(std::move(attribute));
    }

    if (!indexed) {
      indices.resize(vertexCount);
      for (size_t i = 0; i < vertexCount; ++i) indices[i] = static_cast<uint32_t>(i);
    }
    if (mode == 4 && indices.size() % 3 != 0)
      warnings->push_back(name + ": " + std::to_string(indices.size() % 3) +
                          " trailing indices do not form a triangle and were ignored");
    result.indices = toTriangleList(indices, mode);
    *out = std::move(result);
    return Status::ok();
  }
};

Status readPrimitives(const GltfSource& source, Scene* scene, std::vector<GltfPassThroughPrimitive>* passed) {
  const Json& document = source.document;
  PrimitiveReader reader{source};
  const size_t meshCount = gltf_json::arraySize(document, "meshes");
  for (size_t m = 0; m < meshCount; ++m) {
    const Json& mesh = document.at("meshes")[m];
    const Json* primitives = mesh.is_object() ? gltf_json::findArray(mesh, "primitives") : nullptr;
    if (!primitives) return parseError("mesh " + std::to_string(m) + " has no 'primitives' array");
    for (size_t p = 0; p < primitives->size(); ++p) {
      Primitive primitive;
      std::string passReason;
      PWMESH_RETURN_IF_ERROR(reader.read((*primitives)[p], static_cast<int>(m), static_cast<int>(p), &primitive,
                                         &passReason, &scene->warnings));
      if (passReason.empty()) {
        scene->primitives.push_back(std::move(primitive));
      } else {
        passed->push_back({static_cast<int>(m), static_cast<int>(p), passReason});
        scene->warnings.push_back("mesh " + std::to_string(m) + " primitive " + std::to_string(p) +
                                  " is passed through unchanged: " + passReason);
      }
    }
  }
  return Status::ok();
}

// ---- what tinygltf is given -------------------------------------------------------

// glTF allows an accessor without a bufferView (it reads as zeros), and
// `pwmesh convert --fallback none` writes primitives whose indices are such an
// accessor, but tinygltf refuses those. tinygltf is only asked for buffer and
// image bytes, so it gets a copy of the JSON without those `indices`; the
// document we keep and read geometry from is unchanged. Returns false if no
// primitive needed it.
bool dropIndicesWithoutData(Json& document) {
  const Json* accessors = gltf_json::findArray(document, "accessors");
  if (!accessors || !gltf_json::findArray(document, "meshes")) return false;
  bool changed = false;
  for (Json& mesh : document["meshes"]) {
    if (!mesh.is_object() || !gltf_json::findArray(mesh, "primitives")) continue;
    for (Json& primitive : mesh["primitives"]) {
      uint64_t index = 0;
      if (!primitive.is_object() || !gltf_json::has(primitive, "indices") || !gltf_json::asUint(primitive["indices"], &index) ||
          index >= accessors->size())
        continue;
      const Json& accessor = (*accessors)[static_cast<size_t>(index)];
      if (accessor.is_object() && !gltf_json::has(accessor, "bufferView")) {
        primitive.erase("indices");
        changed = true;
      }
    }
  }
  return changed;
}

// The GLB with its JSON chunk replaced by `json` and every other chunk as it was.
std::vector<uint8_t> glbWithJson(const std::vector<uint8_t>& glb, const std::string& json) {
  auto le32 = [&](size_t at) {
    return uint32_t(glb[at]) | uint32_t(glb[at + 1]) << 8 | uint32_t(glb[at + 2]) << 16 | uint32_t(glb[at + 3]) << 24;
  };
  const size_t rest = kGlbHeaderSize + kGlbChunkHeaderSize + le32(kGlbHeaderSize);  // parseGlb checked it
  const size_t end = std::min<size_t>(glb.size(), le32(8));
  std::string padded = json;
  while (padded.size() % 4) padded.push_back(' ');
  std::vector<uint8_t> out;
  auto put32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  put32(kGlbMagic);
  put32(kGlbVersion);
  put32(static_cast<uint32_t>(kGlbHeaderSize + kGlbChunkHeaderSize + padded.size() + (end > rest ? end - rest : 0)));
  put32(static_cast<uint32_t>(padded.size()));
  put32(kGlbChunkJson);
  out.insert(out.end(), padded.begin(), padded.end());
  if (end > rest) out.insert(out.end(), glb.begin() + static_cast<std::ptrdiff_t>(rest), glb.begin() + static_cast<std::ptrdiff_t>(end));
  return out;
}

// ---- the reader -----------------------------------------------------------------

Result<Scene> readGltfUnchecked(const std::string& path) {
  Result<std::vector<uint8_t>> file = readFileBytes(path, kMaxGltfFileBytes);
  if (!file) return file.status();
  const std::vector<uint8_t>& bytes = *file;

  auto source = std::make_shared<GltfSource>();
  source->path = path;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  source->directory = parent.empty() ? "." : parent.string();

  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  source->binary = hasGlbMagic(bytes.data(), bytes.size()) || ext == ".glb";

  GlbChunks glb;
  std::string_view jsonText(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  uint32_t tinygltfLength = static_cast<uint32_t>(bytes.size());
  if (source->binary) {
    Result<GlbChunks> chunks = parseGlb(bytes.data(), bytes.size());
    if (!chunks) return chunks.status().withContext(path);
    glb = *chunks;
    jsonText = glb.json;
    tinygltfLength = glb.declaredLength;
  }
  try {
    source->document = Json::parse(jsonText.begin(), jsonText.end());
  } catch (const Json::parse_error& e) {
    return errorStatus(StatusCode::ParseError, path + ": invalid JSON: " + e.what());
  }
  const Json& document = source->document;
  PWMESH_RETURN_IF_ERROR(checkTopLevel(document).withContext(path));
  PWMESH_RETURN_IF_ERROR(checkRequiredExtensions(document).withContext(path));
  std::vector<uint64_t> bufferSizes;
  PWMESH_RETURN_IF_ERROR(declaredBufferSizes(document, source->binary ? &glb : nullptr, &bufferSizes).withContext(path));
  PWMESH_RETURN_IF_ERROR(checkGltfLayout(document, bufferSizes, dracoFilledAccessors(document)).withContext(path));

  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &refuseWrite, nullptr});
  ImageCapture capture;
  capture.images.resize(gltf_json::arraySize(document, "images"));
  capture.loaded.assign(capture.images.size(), false);
  loader.SetImageLoader(&captureImage, &capture);
  const std::vector<uint8_t>* tinygltfBytes = &bytes;
  std::vector<uint8_t> patched;
  if (Json copy = document; dropIndicesWithoutData(copy)) {
    const std::string json = copy.dump();
    patched = source->binary ? glbWithJson(bytes, json) : std::vector<uint8_t>(json.begin(), json.end());
    tinygltfBytes = &patched;
    tinygltfLength = static_cast<uint32_t>(patched.size());
  }
  tinygltf::Model model;
  std::string err, warn;
  const bool loaded =
      source->binary
          ? loader.LoadBinaryFromMemory(&model, &err, &warn, tinygltfBytes->data(), tinygltfLength, source->directory)
          : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(tinygltfBytes->data()),
                                       static_cast<unsigned int>(tinygltfBytes->size()), source->directory);
  if (!loaded) {
    const StatusCode code = err.find("File not found") != std::string::npos || err.find("File read error") != std::string::npos
                                ? StatusCode::IoError
                                : StatusCode::ParseError;
    return errorStatus(code, path + ": " + oneLine(err.empty() ? "tinygltf could not load the file" : err));
  }

  if (model.buffers.size() != bufferSizes.size())
    return errorStatus(StatusCode::Internal, path + ": tinygltf saw a different number of buffers");
  for (size_t i = 0; i < bufferSizes.size(); ++i) {
    std::vector<unsigned char>& data = model.buffers[i].data;
    if (data.size() < bufferSizes[i])
      return errorStatus(StatusCode::Truncated, path + ": buffer " + std::to_string(i) + " has " +
                                                    std::to_string(data.size()) + " bytes but declares " +
                                                    std::to_string(bufferSizes[i]));
    data.resize(static_cast<size_t>(bufferSizes[i]));
    source->buffers.push_back(std::move(data));
  }
  PWMESH_RETURN_IF_ERROR(collectImages(document, capture, source.get()).withContext(path));

  Scene scene;
  scene.sourcePath = path;
  scene.format = source->binary ? "glb" : "gltf";
  if (const Json* used = gltf_json::findArray(document, "extensionsUsed"))
    for (const Json& entry : *used)
      if (entry.is_string() && isMeshoptExtension(entry.get<std::string>()))
        scene.warnings.push_back(entry.get<std::string>() + " is optional here; read the uncompressed fallback data");
  if (!warn.empty()) scene.warnings.push_back("tinygltf: " + oneLine(warn));
  PWMESH_RETURN_IF_ERROR(readPrimitives(*source, &scene, &source->passedThrough).withContext(path));
  scene.gltf = std::move(source);
  return scene;
}

}  // namespace

Result<Scene> readGltf(const std::string& path) {
  try {
    return readGltfUnchecked(path);
  } catch (const std::exception& e) {
    // The readers return errors as values; this catches what a dependency throws.
    return errorStatus(StatusCode::ParseError, path + ": " + e.what());
  }
}

}  // namespace pwmesh
