#include "pwmesh/converted_check.h"

#include <algorithm>
#include <string>

#include "gltf_json.h"
#include "pwmesh/attribute_quantizer.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_converter.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/lossless_check.h"
#include "pwmesh/position_quantizer.h"
#include "pwmesh/referenced_vertices.h"

namespace pwmesh {
namespace {

using gltf_json::Json;

Status differs(const std::string& message) { return errorStatus(StatusCode::Corrupt, message); }

std::string primitiveName(int mesh, int primitive) {
  return "mesh " + std::to_string(mesh) + " primitive " + std::to_string(primitive);
}

const Json* primitiveJson(const Json& document, int mesh, int primitive) {
  const Json* meshes = gltf_json::findArray(document, "meshes");
  if (!meshes || size_t(mesh) >= meshes->size()) return nullptr;
  const Json* primitives = gltf_json::findArray((*meshes)[size_t(mesh)], "primitives");
  if (!primitives || size_t(primitive) >= primitives->size()) return nullptr;
  return &(*primitives)[size_t(primitive)];
}

const Json* progressiveExtension(const Json& primitive) {
  if (!gltf_json::has(primitive, "extensions") || !gltf_json::has(primitive["extensions"], kProgressiveExtension)) return nullptr;
  return &primitive["extensions"][kProgressiveExtension];
}

// The bytes of a bufferView of the converted file, checked against its buffer.
Result<std::pair<const uint8_t*, size_t>> viewBytes(const GltfSource& source, const Json& index) {
  uint64_t view = 0, buffer = 0, offset = 0, length = 0;
  const Json* views = gltf_json::findArray(source.document, "bufferViews");
  if (!gltf_json::asUint(index, &view) || !views || view >= views->size())
    return differs("bufferView " + index.dump() + " does not exist");
  const Json& v = (*views)[size_t(view)];
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(v, "buffer", 0, &buffer));
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(v, "byteOffset", 0, &offset));
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(v, "byteLength", &length));
  if (buffer >= source.buffers.size() || offset > source.buffers[buffer].size() || length > source.buffers[buffer].size() - offset)
    return differs("bufferView " + std::to_string(view) + " lies outside its buffer");
  return std::make_pair(source.buffers[buffer].data() + offset, size_t(length));
}

}  // namespace

WedgeGridMesh originalOnGrid(const Primitive& source, const codec::StreamHeader& header, Status* status) {
  // The converter encodes only the vertices the triangles use.
  Primitive storage;
  const Primitive& p = referencedVerticesOf(source, storage);
  WedgeGridMesh s;
  s.positions = quantizePositions(p.positions.data(), p.vertexCount(), header.grid);
  s.triangles = p.indices;
  for (uint32_t v = 0; v < p.vertexCount(); ++v) s.wedgeVertex.push_back(v);
  s.stride = header.attributeStride();
  s.wedgeValues.resize(size_t(p.vertexCount()) * size_t(s.stride));
  int offset = 0;
  for (codec::AttributeDescriptor d : header.attributes) {
    const VertexAttribute* a = p.findAttribute(d.name);
    if (!a) {
      *status = differs("the stream has an attribute " + d.name + " the original does not");
      return s;
    }
    const Status quantized = quantizeAttribute(d, a->values.data(), p.vertexCount(), s.wedgeValues.data() + offset, s.stride);
    if (!quantized) {
      *status = quantized;
      return s;
    }
    offset += d.codedComponents();
  }
  if (header.attributes.size() != p.attributes.size())
    *status = differs("the original has " + std::to_string(p.attributes.size()) + " attributes besides POSITION, the stream " +
                      std::to_string(header.attributes.size()));
  return s;
}

namespace {

Result<ConvertedPrimitiveCheck> checkProgressive(const Primitive& original, const GltfSource& converted, const Json& ext,
                                                 int mesh, int primitive) {
  ConvertedPrimitiveCheck out;
  out.mesh = mesh;
  out.primitive = primitive;
  const Json* levels = gltf_json::findArray(ext, "levels");
  if (!levels || levels->empty()) return differs("the extension has no levels");
  codec::StreamDecoder decoder;
  for (size_t k = 0; k < levels->size(); ++k) {
    const Json& level = (*levels)[k];
    const std::string name = "level " + std::to_string(k);
    if (!gltf_json::has(level, "bufferView")) return differs(name + " has no bufferView");
    Result<std::pair<const uint8_t*, size_t>> bytes = viewBytes(converted, level["bufferView"]);
    if (!bytes) return bytes.status().withContext(name);
    const Status decoded = k == 0 ? decoder.decodeBase(bytes->first, bytes->second) : decoder.decodeNext(bytes->first, bytes->second);
    if (!decoded) return differs(name + " does not decode: " + decoded.message());
    uint64_t vertexCount = 0, triangleCount = 0;
    PWMESH_RETURN_IF_ERROR(gltf_json::getUint(level, "vertexCount", &vertexCount).withContext(name));
    PWMESH_RETURN_IF_ERROR(gltf_json::getUint(level, "triangleCount", &triangleCount).withContext(name));
    if (vertexCount != decoder.mesh().wedgeCount() || triangleCount != decoder.mesh().triangleCount())
      return differs(name + " declares " + std::to_string(vertexCount) + " vertices and " + std::to_string(triangleCount) +
                     " triangles but decodes to " + std::to_string(decoder.mesh().wedgeCount()) + " and " +
                     std::to_string(decoder.mesh().triangleCount()));
  }
  const codec::MeshState& last = decoder.mesh();
  out.levels = static_cast<uint32_t>(levels->size());
  out.vertices = last.wedgeCount();
  out.triangles = last.triangleCount();
  out.quantBits = decoder.header().grid.bits;
  out.adaptive = last.adaptive;

  Status status;
  const WedgeGridMesh expected = originalOnGrid(original, decoder.header(), &status);
  PWMESH_RETURN_IF_ERROR(status);
  if (last.adaptive) {
    double maxErrorGrid = 0;
    status = checkWithinPrecision({expected.positions, expected.triangles}, {last.positions, last.triangles}, last.precisionShift,
                                  maxErrorGrid);
  } else if (decoder.header().attributes.empty()) {
    status = checkSameOnGrid({expected.positions, expected.triangles}, {last.positions, last.triangles});
  } else {
    status = checkSameWithAttributes(expected, {last.positions, last.cornerWedges, last.wedgeVertex, last.wedgeValues, last.attributeStride});
  }
  if (!status) return differs("the last level is not the original: " + status.message());
  return out;
}

// Two accessors hold the same values (and are presented the same way).
Status sameAccessor(const GltfSource& a, const Json& indexA, const GltfSource& b, const Json& indexB, const std::string& what) {
  uint64_t ia = 0, ib = 0;
  if (!gltf_json::asUint(indexA, &ia) || !gltf_json::asUint(indexB, &ib)) return differs(what + ": not an accessor index");
  Result<AccessorValues> va = decodeAccessor(a, size_t(ia));
  if (!va) return va.status().withContext(what + " in the original");
  Result<AccessorValues> vb = decodeAccessor(b, size_t(ib));
  if (!vb) return vb.status().withContext(what + " in the converted file");
  if (va->type != vb->type || va->componentType != vb->componentType || va->normalized != vb->normalized)
    return differs(what + ": the accessor type changed");
  if (va->values != vb->values) return differs(what + ": the values changed");
  return Status::ok();
}

// Every accessor reference of a passed-through primitive, by value.
Status samePrimitiveData(const GltfSource& a, const Json& pa, const GltfSource& b, const Json& pb, const std::string& name) {
  for (const char* key : {"mode", "material"})
    if (pa.value(key, Json()) != pb.value(key, Json())) return differs(name + ": '" + key + "' changed");
  const Json attributesA = pa.value("attributes", Json::object()), attributesB = pb.value("attributes", Json::object());
  if (attributesA.size() != attributesB.size()) return differs(name + ": its attributes changed");
  for (auto& [semantic, index] : attributesA.items()) {
    if (!attributesB.contains(semantic)) return differs(name + ": attribute " + semantic + " is missing");
    PWMESH_RETURN_IF_ERROR(sameAccessor(a, index, b, attributesB[semantic], name + " " + semantic));
  }
  if (pa.contains("indices") != pb.contains("indices")) return differs(name + ": its indices changed");
  if (pa.contains("indices")) PWMESH_RETURN_IF_ERROR(sameAccessor(a, pa["indices"], b, pb["indices"], name + " indices"));
  const Json targetsA = pa.value("targets", Json::array()), targetsB = pb.value("targets", Json::array());
  if (targetsA.size() != targetsB.size()) return differs(name + ": its morph targets changed");
  for (size_t t = 0; t < targetsA.size(); ++t)
    for (auto& [semantic, index] : targetsA[t].items()) {
      if (!targetsB[t].contains(semantic)) return differs(name + ": target " + std::to_string(t) + " lost " + semantic);
      PWMESH_RETURN_IF_ERROR(sameAccessor(a, index, b, targetsB[t][semantic], name + " target " + std::to_string(t) + " " + semantic));
    }
  return Status::ok();
}

bool hasDracoPrimitive(const Json& document) {
  for (const Json& mesh : document.value("meshes", Json::array()))
    for (const Json& primitive : mesh.value("primitives", Json::array()))
      if (gltf_json::has(primitive, "extensions") && gltf_json::has(primitive["extensions"], "KHR_draco_mesh_compression"))
        return true;
  return false;
}

// The document around the meshes: what the converter copies verbatim.
Status sameDocument(const GltfSource& a, const GltfSource& b) {
  const Json& da = a.document;
  const Json& db = b.document;
  for (const char* key : {"asset", "scene", "scenes", "nodes", "materials", "textures", "samplers", "cameras", "extensions", "extras"})
    if (da.value(key, Json()) != db.value(key, Json())) return differs(std::string("'") + key + "' changed");
  for (const char* list : {"extensionsUsed", "extensionsRequired"})
    for (const Json& name : da.value(list, Json::array())) {
      // The converter decodes Draco input; the extension goes with the last Draco primitive.
      if (name == "KHR_draco_mesh_compression" && !hasDracoPrimitive(db)) continue;
      const Json names = db.value(list, Json::array());
      if (std::find(names.begin(), names.end(), name) == names.end()) return differs(std::string(list) + " lost " + name.dump());
    }

  const Json skinsA = da.value("skins", Json::array()), skinsB = db.value("skins", Json::array());
  if (skinsA.size() != skinsB.size()) return differs("the number of skins changed");
  for (size_t s = 0; s < skinsA.size(); ++s) {
    Json ja = skinsA[s], jb = skinsB[s];
    if (ja.contains("inverseBindMatrices") != jb.contains("inverseBindMatrices")) return differs("skin " + std::to_string(s) + " changed");
    if (ja.contains("inverseBindMatrices"))
      PWMESH_RETURN_IF_ERROR(sameAccessor(a, ja["inverseBindMatrices"], b, jb["inverseBindMatrices"],
                                          "skin " + std::to_string(s) + " inverseBindMatrices"));
    ja.erase("inverseBindMatrices");
    jb.erase("inverseBindMatrices");
    if (ja != jb) return differs("skin " + std::to_string(s) + " changed");
  }

  const Json animationsA = da.value("animations", Json::array()), animationsB = db.value("animations", Json::array());
  if (animationsA.size() != animationsB.size()) return differs("the number of animations changed");
  for (size_t i = 0; i < animationsA.size(); ++i) {
    const std::string name = "animation " + std::to_string(i);
    Json ja = animationsA[i], jb = animationsB[i];
    const Json samplersA = ja.value("samplers", Json::array()), samplersB = jb.value("samplers", Json::array());
    if (samplersA.size() != samplersB.size()) return differs(name + ": the number of samplers changed");
    for (size_t s = 0; s < samplersA.size(); ++s) {
      for (const char* key : {"input", "output"})
        PWMESH_RETURN_IF_ERROR(sameAccessor(a, samplersA[s].value(key, Json()), b, samplersB[s].value(key, Json()),
                                            name + " sampler " + std::to_string(s) + " " + key));
      if (samplersA[s].value("interpolation", Json()) != samplersB[s].value("interpolation", Json()))
        return differs(name + " sampler " + std::to_string(s) + ": interpolation changed");
    }
    ja.erase("samplers");
    jb.erase("samplers");
    if (ja != jb) return differs(name + " changed");
  }

  if (a.images.size() != b.images.size()) return differs("the number of images changed");
  for (size_t i = 0; i < a.images.size(); ++i)
    if (a.images[i].bytes != b.images[i].bytes) return differs("image " + std::to_string(i) + " changed");

  const Json meshesA = da.value("meshes", Json::array()), meshesB = db.value("meshes", Json::array());
  if (meshesA.size() != meshesB.size()) return differs("the number of meshes changed");
  for (size_t m = 0; m < meshesA.size(); ++m) {
    Json ja = meshesA[m], jb = meshesB[m];
    if (ja.value("primitives", Json::array()).size() != jb.value("primitives", Json::array()).size())
      return differs("mesh " + std::to_string(m) + ": the number of primitives changed");
    ja.erase("primitives");
    jb.erase("primitives");
    if (ja != jb) return differs("mesh " + std::to_string(m) + " changed");
  }
  return Status::ok();
}

Result<ConvertedCheck> check(const Scene& original, const Scene& converted) {
  if (!converted.gltf) return errorStatus(StatusCode::InvalidArgument, converted.sourcePath + " is not a glTF file");
  const GltfSource& out = *converted.gltf;
  ConvertedCheck result;
  for (size_t i = 0; i < original.primitives.size(); ++i) {
    const Primitive& p = original.primitives[i];
    const int mesh = original.gltf ? p.mesh : 0;
    const int primitive = original.gltf ? p.primitive : int(i);
    const std::string name = primitiveName(mesh, primitive);
    const Json* json = primitiveJson(out.document, mesh, primitive);
    if (!json) return differs(name + " is missing");
    if (const Json* ext = progressiveExtension(*json)) {
      Result<ConvertedPrimitiveCheck> checked = checkProgressive(p, out, *ext, mesh, primitive);
      if (!checked) return checked.status().withContext(name);
      result.progressive.push_back(*checked);
      if (original.gltf) {
        const Json& before = *primitiveJson(original.gltf->document, mesh, primitive);
        if (before.value("material", Json()) != json->value("material", Json())) return differs(name + ": its material changed");
      }
    } else if (original.gltf) {  // the converter refused it: it must be as it was
      PWMESH_RETURN_IF_ERROR(samePrimitiveData(*original.gltf, *primitiveJson(original.gltf->document, mesh, primitive), out,
                                               *json, name));
      ++result.passedThrough;
    } else {
      return differs(name + " has no " + kProgressiveExtension);
    }
  }
  if (original.gltf) {
    for (const GltfPassThroughPrimitive& p : original.gltf->passedThrough) {
      const std::string name = primitiveName(p.mesh, p.primitive);
      const Json* before = primitiveJson(original.gltf->document, p.mesh, p.primitive);
      const Json* after = primitiveJson(out.document, p.mesh, p.primitive);
      if (!before || !after) return differs(name + " is missing");
      PWMESH_RETURN_IF_ERROR(samePrimitiveData(*original.gltf, *before, out, *after, name));
      ++result.passedThrough;
    }
    PWMESH_RETURN_IF_ERROR(sameDocument(*original.gltf, out));
  }
  return result;
}

}  // namespace

Result<ConvertedCheck> checkConverted(const Scene& original, const Scene& converted) {
  try {
    return check(original, converted);
  } catch (const nlohmann::json::exception& e) {
    return errorStatus(StatusCode::ParseError, converted.sourcePath + ": malformed glTF JSON: " + e.what());
  }
}

}  // namespace pwmesh
