#include "pwmesh/gltf_converter.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "draco_primitive_decoder.h"
#include "gltf_json.h"
#include "parallel_for.h"
#include "primitive_levels.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_passthrough.h"

namespace pwmesh {
namespace {

using gltf_json::Json;

// A GltfSource for an OBJ/PLY/OFF scene: one scene, one node, one mesh whose
// primitives the converter fills in. No material: glTF's default applies.
GltfSource syntheticSource(const Scene& scene) {
  GltfSource source;
  source.path = scene.sourcePath;
  Json primitives = Json::array();
  for (size_t i = 0; i < scene.primitives.size(); ++i) primitives.push_back({{"attributes", Json::object()}});
  source.document = {{"asset", {{"version", "2.0"}, {"generator", "pwmesh convert"}}},
                     {"scene", 0},
                     {"scenes", Json::array({{{"nodes", Json::array({0})}}})},
                     {"nodes", Json::array({{{"mesh", 0}}})},
                     {"meshes", Json::array({{{"primitives", primitives}}})}};
  return source;
}

void addIndex(const Json& value, std::set<uint64_t>& out) {
  uint64_t index = 0;
  if (gltf_json::asUint(value, &index)) out.insert(index);
}

// Calls f(json&) on every place that holds an accessor index, other than the
// attributes/indices of primitives in `skip` (mesh, primitive).
template <typename F>
void forEachAccessorReference(Json& document, const std::set<std::pair<int, int>>& skip, F&& f) {
  gltf_json::forEachPrimitive(document, [&](int m, int p, Json& primitive) {
    if (!skip.count({m, p})) {
      if (gltf_json::has(primitive, "attributes") && primitive["attributes"].is_object())
        for (auto& [name, value] : primitive["attributes"].items()) f(value);
      if (gltf_json::has(primitive, "indices")) f(primitive["indices"]);
    }
    if (gltf_json::findArray(primitive, "targets"))
      for (Json& target : primitive["targets"])
        if (target.is_object())
          for (auto& [name, value] : target.items()) f(value);
    if (gltf_json::has(primitive, "extensions") && gltf_json::has(primitive["extensions"], kProgressiveExtension)) {
      Json& ext = primitive["extensions"][kProgressiveExtension];
      if (gltf_json::has(ext, "attributes"))
        for (auto& [name, value] : ext["attributes"].items()) f(value);
    }
  });
  if (gltf_json::findArray(document, "skins"))
    for (Json& skin : document["skins"])
      if (gltf_json::has(skin, "inverseBindMatrices")) f(skin["inverseBindMatrices"]);
  if (gltf_json::findArray(document, "animations"))
    for (Json& animation : document["animations"])
      if (gltf_json::findArray(animation, "samplers"))
        for (Json& sampler : animation["samplers"]) {
          if (gltf_json::has(sampler, "input")) f(sampler["input"]);
          if (gltf_json::has(sampler, "output")) f(sampler["output"]);
        }
  if (gltf_json::findArray(document, "nodes"))
    for (Json& node : document["nodes"])
      if (gltf_json::has(node, "extensions") && gltf_json::has(node["extensions"], "EXT_mesh_gpu_instancing")) {
        Json& ext = node["extensions"]["EXT_mesh_gpu_instancing"];
        if (gltf_json::has(ext, "attributes"))
          for (auto& [name, value] : ext["attributes"].items()) f(value);
      }
}

// The bufferViews an accessor reads (its own and its sparse blocks').
std::set<uint64_t> viewsOfAccessor(const Json& accessor) {
  std::set<uint64_t> views;
  if (gltf_json::has(accessor, "bufferView")) addIndex(accessor["bufferView"], views);
  if (gltf_json::has(accessor, "sparse")) {
    const Json& sparse = accessor["sparse"];
    for (const char* part : {"indices", "values"})
      if (gltf_json::has(sparse, part) && gltf_json::has(sparse[part], "bufferView")) addIndex(sparse[part]["bufferView"], views);
  }
  return views;
}

void removeExtensionName(Json& document, const char* list, const char* extension) {
  if (!gltf_json::findArray(document, list)) return;
  Json kept = Json::array();
  for (const Json& name : document[list])
    if (name != extension) kept.push_back(name);
  if (kept.empty()) document.erase(list);
  else document[list] = kept;
}

// Calls f(mesh, primitive, bufferView) for every KHR_draco_mesh_compression primitive.
template <typename F>
void forEachDracoView(const Json& document, F&& f) {
  gltf_json::forEachPrimitive(document, [&](int m, int p, const Json& primitive) {
    const Json* draco = dracoExtensionOf(primitive);
    uint64_t view = 0;
    if (draco && gltf_json::has(*draco, "bufferView") && gltf_json::asUint(draco->at("bufferView"), &view)) f(m, p, view);
  });
}

// The re-encoded primitives keep no KHR_draco_mesh_compression; once no
// primitive has it, it leaves extensionsUsed/Required too.
void removeDracoExtension(Json& document, const std::set<std::pair<int, int>>& replaced) {
  bool stillUsed = false;
  gltf_json::forEachPrimitive(document, [&](int m, int p, Json& primitive) {
    if (!dracoExtensionOf(primitive)) return;
    if (!replaced.count({m, p})) {
      stillUsed = true;
      return;
    }
    Json& extensions = primitive["extensions"];
    extensions.erase(kDracoExtension);
    if (extensions.empty()) primitive.erase("extensions");
  });
  if (!stillUsed) {
    removeExtensionName(document, "extensionsUsed", kDracoExtension);
    removeExtensionName(document, "extensionsRequired", kDracoExtension);
  }
}

// Which source bufferViews to keep: all but those only the replaced
// primitives' own accessors read. Returns the accessors that become unused.
std::set<uint64_t> planDrops(const GltfSource& source, const std::set<std::pair<int, int>>& replaced, std::vector<bool>& keepViews) {
  Json document = source.document;
  std::set<uint64_t> used, replacedAccessors;
  forEachAccessorReference(document, replaced, [&](Json& v) { addIndex(v, used); });
  std::set<std::pair<int, int>> none;
  forEachAccessorReference(document, none, [&](Json& v) { addIndex(v, replacedAccessors); });
  std::set<uint64_t> freed;
  for (uint64_t a : replacedAccessors)
    if (!used.count(a)) freed.insert(a);

  const size_t viewCount = gltf_json::arraySize(source.document, "bufferViews");
  std::vector<int> readers(viewCount, 0), freedReaders(viewCount, 0);
  if (const Json* accessors = gltf_json::findArray(source.document, "accessors"))
    for (size_t a = 0; a < accessors->size(); ++a)
      for (uint64_t v : viewsOfAccessor((*accessors)[a]))
        if (v < viewCount) {
          ++readers[v];
          if (freed.count(a)) ++freedReaders[v];
        }
  // A KHR_draco_mesh_compression bufferView is read by its primitives; a
  // replaced primitive no longer reads it.
  forEachDracoView(source.document, [&](int mesh, int primitive, uint64_t v) {
    if (v >= viewCount) return;
    ++readers[v];
    if (replaced.count({mesh, primitive})) ++freedReaders[v];
  });
  keepViews.assign(viewCount, true);
  for (size_t v = 0; v < viewCount; ++v)
    if (readers[v] > 0 && readers[v] == freedReaders[v]) keepViews[v] = false;
  return freed;
}

// The freed accessors may read dropped views; they are removed at the end,
// and until then read nothing.
void detachAccessors(Json& document, const std::set<uint64_t>& freed) {
  if (!gltf_json::findArray(document, "accessors")) return;
  Json& accessors = document["accessors"];
  for (uint64_t a : freed)
    if (a < accessors.size()) {
      accessors[a].erase("bufferView");
      accessors[a].erase("sparse");
    }
}

// Removes the given accessors and renumbers every known reference.
void removeAccessors(Json& document, const std::set<uint64_t>& freed) {
  if (freed.empty() || !gltf_json::findArray(document, "accessors")) return;
  Json& accessors = document["accessors"];
  std::vector<int64_t> remap(accessors.size(), -1);
  Json kept = Json::array();
  for (size_t a = 0; a < accessors.size(); ++a) {
    if (freed.count(a)) continue;
    remap[a] = int64_t(kept.size());
    kept.push_back(std::move(accessors[a]));
  }
  accessors = std::move(kept);
  std::set<std::pair<int, int>> none;
  forEachAccessorReference(document, none, [&](Json& v) {
    uint64_t index = 0;
    if (gltf_json::asUint(v, &index) && index < remap.size() && remap[index] >= 0) v = remap[index];
  });
}

template <typename T>
std::vector<uint8_t> bytesOf(const std::vector<T>& values) {
  std::vector<uint8_t> out(values.size() * sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;
}

const char* typeOf(int components) {
  static const char* kTypes[] = {"SCALAR", "SCALAR", "VEC2", "VEC3", "VEC4"};
  return kTypes[components];
}

// Vertex data for one attribute in its output componentType, each element
// padded to 4 bytes as glTF requires for vertex attributes. Returns the stride.
std::vector<uint8_t> packAttribute(const std::vector<float>& values, int components, ComponentType type, size_t count,
                                   int* stride) {
  const int size = componentByteSize(type);
  const int element = size * components;
  *stride = (element + 3) / 4 * 4;
  std::vector<uint8_t> out(count * size_t(*stride), 0);
  for (size_t v = 0; v < count; ++v)
    for (int c = 0; c < components; ++c) {
      const float x = values[v * size_t(components) + size_t(c)];
      uint8_t* p = out.data() + v * size_t(*stride) + size_t(c) * size_t(size);
      switch (type) {
        case ComponentType::Float: std::memcpy(p, &x, 4); break;
        case ComponentType::UInt8: *p = static_cast<uint8_t>(std::lround(x)); break;
        case ComponentType::Int8: *p = static_cast<uint8_t>(static_cast<int8_t>(std::lround(x))); break;
        case ComponentType::UInt16: { const uint16_t q = static_cast<uint16_t>(std::lround(x)); std::memcpy(p, &q, 2); break; }
        case ComponentType::Int16: { const int16_t q = static_cast<int16_t>(std::lround(x)); std::memcpy(p, &q, 2); break; }
        case ComponentType::UInt32: { const uint32_t q = static_cast<uint32_t>(std::llround(x)); std::memcpy(p, &q, 4); break; }
      }
    }
  return out;
}

// Fallback values a glTF validator accepts: weights that sum to one, colours in [0, 1].
void tidyForGltf(const std::string& name, int components, std::vector<float>& values) {
  if (name.rfind("WEIGHTS_", 0) == 0) {
    for (size_t v = 0; v + size_t(components) <= values.size(); v += size_t(components)) {
      double sum = 0;
      for (int c = 0; c < components; ++c) sum += values[v + size_t(c)];
      if (sum > 0)
        for (int c = 0; c < components; ++c) values[v + size_t(c)] = static_cast<float>(values[v + size_t(c)] / sum);
    }
  } else if (name.rfind("COLOR_", 0) == 0) {
    for (float& x : values) x = std::min(1.0f, std::max(0.0f, x));
  }
}

// Writes the fallback accessors of one primitive and points it at them.
// Returns attribute name -> accessor index (POSITION included).
Result<std::map<std::string, int>> writeFallback(GlbBuilder& builder, Json& primitive, const PrimitiveLevels& levels,
                                                 FallbackMode mode) {
  const DecodedLevel& level = levels.fallback;
  const bool data = mode != FallbackMode::None;
  const size_t n = level.vertexCount;
  std::map<std::string, int> accessors;
  Json attributes = Json::object();

  auto add = [&](const std::string& name, std::vector<float> values, int components, ComponentType type,
                 bool withBounds) -> Status {
    tidyForGltf(name, components, values);
    AccessorSpec spec;
    spec.componentType = type;
    spec.count = n;
    spec.type = typeOf(components);
    if (data) {
      int stride = 0;
      const std::vector<uint8_t> bytes = packAttribute(values, components, type, n, &stride);
      const int element = componentByteSize(type) * components;
      spec.bufferView = builder.addBufferView(bytes, stride != element ? stride : 0, kTargetArrayBuffer);
    }
    if (withBounds) {
      spec.min = Json::array();
      spec.max = Json::array();
      for (int c = 0; c < components; ++c) {
        float lo = values[size_t(c)], hi = lo;
        for (size_t v = 0; v < n; ++v) {
          lo = std::min(lo, values[v * size_t(components) + size_t(c)]);
          hi = std::max(hi, values[v * size_t(components) + size_t(c)]);
        }
        spec.min.push_back(lo);
        spec.max.push_back(hi);
      }
    }
    Result<int> index = builder.addAccessor(spec);
    if (!index) return index.status().withContext(name);
    accessors[name] = *index;
    attributes[name] = *index;
    return Status::ok();
  };

  PWMESH_RETURN_IF_ERROR(add("POSITION", level.positions, 3, ComponentType::Float, true));
  const auto& descriptors = levels.summary.attributes;
  for (size_t a = 0; a < descriptors.size(); ++a) {
    const codec::AttributeDescriptor& d = descriptors[a];
    PWMESH_RETURN_IF_ERROR(add(d.name, level.attributes[a], d.components, static_cast<ComponentType>(d.componentType), false));
  }

  AccessorSpec indices;
  indices.componentType = n <= 65535 ? ComponentType::UInt16 : ComponentType::UInt32;
  indices.count = level.indices.size();
  if (data) {
    if (indices.componentType == ComponentType::UInt16) {
      std::vector<uint16_t> shorts(level.indices.begin(), level.indices.end());
      indices.bufferView = builder.addBufferView(bytesOf(shorts), 0, kTargetElementArrayBuffer);
    } else {
      indices.bufferView = builder.addBufferView(bytesOf(level.indices), 0, kTargetElementArrayBuffer);
    }
  }
  Result<int> indexAccessor = builder.addAccessor(indices);
  if (!indexAccessor) return indexAccessor.status().withContext("indices");

  primitive["attributes"] = attributes;
  primitive["indices"] = *indexAccessor;
  primitive.erase("mode");  // triangles, the default
  return accessors;
}

void addExtensionName(Json& document, const char* list) {
  Json& names = document[list];
  if (!names.is_array()) names = Json::array();
  for (const Json& name : names)
    if (name == kProgressiveExtension) return;
  names.push_back(kProgressiveExtension);
}

std::string primitiveName(int mesh, int primitive) {
  return "mesh " + std::to_string(mesh) + " primitive " + std::to_string(primitive);
}

// A file name as a relative URI reference: everything but unreserved characters
// percent-encoded, so that no name can be read as a scheme, a query or a path.
std::string percentEncoded(const std::string& name) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : name) {
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (alnum || c == '-' || c == '.' || c == '_' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back('%');
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    }
  }
  return out;
}

// What convert and exportLevel both start from: the source's document and the
// bufferViews `keep` says, the freed accessors detached, references renumbered,
// images embedded. The Draco extension of the `dracoReplaced` primitives goes
// first, since it may read a dropped view.
Status startGlb(const GltfSource& source, const std::vector<bool>& keep, const std::set<uint64_t>& freed,
                const std::set<std::pair<int, int>>* dracoReplaced, GlbBuilder& builder) {
  Result<std::vector<int>> remap = copyBufferViews(source, builder, keep);
  if (!remap) return remap.status();
  detachAccessors(builder.document(), freed);
  if (dracoReplaced) removeDracoExtension(builder.document(), *dracoReplaced);
  PWMESH_RETURN_IF_ERROR(remapBufferViewReferences(builder.document(), *remap));
  return embedImages(source, builder);
}

Result<ConvertResult> convert(const Scene& scene, const ConvertOptions& options) {
  ConvertResult result;
  const GltfSource source = scene.gltf ? *scene.gltf : syntheticSource(scene);
  result.passedThrough = source.passedThrough;
  for (const GltfPassThroughPrimitive& p : source.passedThrough)
    result.warnings.push_back(primitiveName(p.mesh, p.primitive) + " passed through unchanged: " + p.reason);

  // Encode first: a primitive the codec refuses stays as it was. The
  // primitives are independent: they encode at once on options.threads
  // threads, the largest first (so that the threads finish together), and
  // are taken in scene order below, so the output is the same for any count.
  const size_t count = scene.primitives.size();
  std::vector<std::optional<Result<PrimitiveLevels>>> outcomes(count);
  std::vector<bool> progressiveAlready(count, false);
  std::vector<size_t> jobs;
  for (size_t i = 0; i < count; ++i) {
    const Primitive& p = scene.primitives[i];
    if (scene.gltf) {
      const Json& json = source.document["meshes"][size_t(p.mesh)]["primitives"][size_t(p.primitive)];
      progressiveAlready[i] = gltf_json::has(json, "extensions") && gltf_json::has(json["extensions"], kProgressiveExtension);
    }
    if (!progressiveAlready[i]) jobs.push_back(i);
  }
  std::stable_sort(jobs.begin(), jobs.end(),
                   [&](size_t a, size_t b) { return scene.primitives[a].triangleCount() > scene.primitives[b].triangleCount(); });
  // Progress: the triangles of every primitive, each counted by the fraction of it done.
  uint64_t trianglesTotal = 0;
  for (const Primitive& p : scene.primitives) trianglesTotal += p.triangleCount();
  std::vector<double> fractionDone(count, 0.0);
  std::mutex progressMutex;
  auto reportProgress = [&](size_t i, double fraction) {
    if (!options.progress) return;
    std::lock_guard<std::mutex> lock(progressMutex);
    fractionDone[i] = std::max(fractionDone[i], fraction);
    double done = 0;
    for (size_t j = 0; j < count; ++j) done += fractionDone[j] * double(scene.primitives[j].triangleCount());
    options.progress(std::min(uint64_t(done), trianglesTotal), trianglesTotal);
  };
  if (options.progress) options.progress(0, trianglesTotal);
  // The threads left over from the primitives measure each primitive's levels (a single primitive gets them all).
  const unsigned primitiveThreads = threadsFor(jobs.size(), options.threads);
  const unsigned levelThreads = std::max(1u, threadCount(options.threads) / primitiveThreads);
  parallelFor(jobs, primitiveThreads, [&](size_t i) {
    outcomes[i] = encodePrimitiveLevels(scene.primitives[i], options, [&, i](double fraction) { reportProgress(i, fraction); }, levelThreads);
  });

  std::vector<PrimitiveLevels> encoded;
  std::set<std::pair<int, int>> replaced;
  for (size_t i = 0; i < count; ++i) {
    // An OBJ/PLY/OFF scene's primitives are the synthetic mesh 0's, in order.
    const int mesh = scene.gltf ? scene.primitives[i].mesh : 0, primitive = scene.gltf ? scene.primitives[i].primitive : int(i);
    if (progressiveAlready[i]) {
      const std::string reason = "it is progressive already";
      result.warnings.push_back(primitiveName(mesh, primitive) + " passed through unchanged: " + reason);
      result.passedThrough.push_back({mesh, primitive, reason});
      continue;
    }
    Result<PrimitiveLevels>& levels = *outcomes[i];
    if (!levels) {
      result.warnings.push_back(primitiveName(mesh, primitive) + " passed through unchanged: " + levels.status().message());
      result.passedThrough.push_back({mesh, primitive, levels.status().message()});
      if (!scene.gltf) return levels.status();  // nothing to pass through
      continue;
    }
    levels->summary.mesh = mesh;
    levels->summary.primitive = primitive;
    levels->summary.sceneIndex = i;
    if (const uint32_t n = levels->summary.unreferencedVertices)
      result.warnings.push_back(primitiveName(mesh, primitive) + ": " + std::to_string(n) + " of its " +
                                std::to_string(levels->summary.sourceVertices) +
                                " vertices are not encoded: no triangle uses them, so no client draws them");
    replaced.insert({mesh, primitive});
    encoded.push_back(std::move(*levels));
  }

  if (options.progress) options.progress(trianglesTotal, trianglesTotal);

  std::vector<bool> keep;
  const std::set<uint64_t> freed = planDrops(source, replaced, keep);
  GlbBuilder builder(documentWithoutBinary(source));
  PWMESH_RETURN_IF_ERROR(startGlb(source, keep, freed, &replaced, builder));

  Json& document = builder.document();
  std::vector<std::map<std::string, int>> attributeAccessors;
  for (const PrimitiveLevels& levels : encoded) {
    const ConvertedPrimitive& s = levels.summary;
    Json& primitive = document["meshes"][size_t(s.mesh)]["primitives"][size_t(s.primitive)];
    Result<std::map<std::string, int>> accessors = writeFallback(builder, primitive, levels, options.fallback);
    if (!accessors) return accessors.status().withContext(primitiveName(s.mesh, s.primitive));
    attributeAccessors.push_back(std::move(*accessors));
  }
  // The levels last, in order and contiguous: a loader streams the file's tail.
  for (size_t i = 0; i < encoded.size(); ++i) {
    const PrimitiveLevels& levels = encoded[i];
    const ConvertedPrimitive& s = levels.summary;
    Json ext = {{"version", codec::kVersionMajor}, {"levels", Json::array()}, {"attributes", Json::object()}};
    for (size_t k = 0; k < s.levels.size(); ++k) {
      const ConvertedLevel& level = s.levels[k];
      const uint8_t* bytes = levels.stream.data() + levels.levelOffsets[k];
      int view = 0;
      if (options.splitLevels) {
        ConvertedFile file;
        file.name = levelFileName(options.splitLevelsStem, s.mesh, s.primitive, k);
        file.uri = percentEncoded(file.name);
        file.bytes.assign(bytes, bytes + level.bytes);
        view = builder.addExternalBufferView(file.uri, file.bytes.size());
        result.levelFiles.push_back(std::move(file));
      } else {
        view = builder.addBufferView(bytes, level.bytes, 0, 0, 1);
      }
      ext["levels"].push_back({{"bufferView", view},
                               {"vertexCount", level.vertices},
                               {"triangleCount", level.triangles},
                               {"byteLength", level.bytes},
                               {"error", level.error}});
    }
    for (const auto& [name, index] : attributeAccessors[i]) ext["attributes"][name] = index;
    document["meshes"][size_t(s.mesh)]["primitives"][size_t(s.primitive)]["extensions"][kProgressiveExtension] = ext;
    result.primitives.push_back(s);
  }
  if (!encoded.empty()) {
    addExtensionName(document, "extensionsUsed");
    if (options.fallback == FallbackMode::None) addExtensionName(document, "extensionsRequired");
  }
  removeAccessors(document, freed);
  Result<std::vector<uint8_t>> glb = builder.finish();
  if (!glb) return glb.status();
  result.glb = std::move(*glb);
  return result;
}

// The bytes of a bufferView in the source, checked.
Result<std::pair<const uint8_t*, size_t>> viewBytes(const GltfSource& source, uint64_t index) {
  const Json* views = gltf_json::findArray(source.document, "bufferViews");
  if (!views || index >= views->size()) return errorStatus(StatusCode::ParseError, "bufferView " + std::to_string(index) + " does not exist");
  const Json& view = (*views)[index];
  uint64_t buffer = 0, offset = 0, length = 0;
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(view, "buffer", 0, &buffer));
  PWMESH_RETURN_IF_ERROR(gltf_json::getOptionalUint(view, "byteOffset", 0, &offset));
  PWMESH_RETURN_IF_ERROR(gltf_json::getUint(view, "byteLength", &length));
  if (buffer >= source.buffers.size() || offset > source.buffers[buffer].size() || length > source.buffers[buffer].size() - offset)
    return errorStatus(StatusCode::ParseError, "bufferView " + std::to_string(index) + " lies outside its buffer");
  return std::make_pair(source.buffers[buffer].data() + offset, static_cast<size_t>(length));
}

Result<std::vector<uint8_t>> exportLevel(const GltfSource& source, uint32_t wanted) {
  std::set<std::pair<int, int>> progressive;
  std::vector<PrimitiveLevels> decoded;
  std::vector<bool> levelView(gltf_json::arraySize(source.document, "bufferViews"), false);
  const Json* meshes = gltf_json::findArray(source.document, "meshes");
  for (size_t m = 0; meshes && m < meshes->size(); ++m) {
    const Json* primitives = gltf_json::findArray((*meshes)[m], "primitives");
    for (size_t p = 0; primitives && p < primitives->size(); ++p) {
      const Json& primitive = (*primitives)[p];
      if (!gltf_json::has(primitive, "extensions") || !gltf_json::has(primitive["extensions"], kProgressiveExtension)) continue;
      const std::string name = primitiveName(int(m), int(p));
      const Json& ext = primitive["extensions"][kProgressiveExtension];
      if (!gltf_json::findArray(ext, "levels") || ext["levels"].empty())
        return errorStatus(StatusCode::ParseError, name + ": the extension has no levels");
      codec::StreamDecoder decoder;
      const size_t count = ext["levels"].size();
      for (size_t k = 0; k < count; ++k) {
        uint64_t view = 0;
        PWMESH_RETURN_IF_ERROR(gltf_json::getUint(ext["levels"][k], "bufferView", &view).withContext(name));
        Result<std::pair<const uint8_t*, size_t>> bytes = viewBytes(source, view);
        if (!bytes) return bytes.status().withContext(name);
        levelView[view] = true;
        if (k > wanted) continue;
        const Status status = k == 0 ? decoder.decodeBase(bytes->first, bytes->second) : decoder.decodeNext(bytes->first, bytes->second);
        if (!status) return status.withContext(name + " level " + std::to_string(k));
      }
      PrimitiveLevels levels;
      levels.summary.mesh = int(m);
      levels.summary.primitive = int(p);
      levels.summary.attributes = decoder.header().attributes;
      levels.fallback = decodedLevelOf(decoder);
      decoded.push_back(std::move(levels));
      progressive.insert({int(m), int(p)});
    }
  }
  std::vector<bool> keep;
  const std::set<uint64_t> freed = planDrops(source, progressive, keep);
  for (size_t v = 0; v < keep.size(); ++v)
    if (levelView[v]) keep[v] = false;
  GlbBuilder builder(documentWithoutBinary(source));
  PWMESH_RETURN_IF_ERROR(startGlb(source, keep, freed, nullptr, builder));
  Json& document = builder.document();
  for (const PrimitiveLevels& levels : decoded) {
    Json& primitive = document["meshes"][size_t(levels.summary.mesh)]["primitives"][size_t(levels.summary.primitive)];
    Result<std::map<std::string, int>> accessors = writeFallback(builder, primitive, levels, FallbackMode::Full);
    if (!accessors) return accessors.status();
    primitive["extensions"].erase(kProgressiveExtension);
    if (primitive["extensions"].empty()) primitive.erase("extensions");
  }
  removeExtensionName(document, "extensionsUsed", kProgressiveExtension);
  removeExtensionName(document, "extensionsRequired", kProgressiveExtension);
  removeAccessors(document, freed);
  return builder.finish();
}

}  // namespace

std::string levelFileName(const std::string& stem, int mesh, int primitive, size_t level) {
  return stem + "_m" + std::to_string(mesh) + "_p" + std::to_string(primitive) + "_level" + std::to_string(level) + ".bin";
}

Result<std::vector<uint8_t>> exportProgressiveLevel(const GltfSource& source, uint32_t level) {
  try {
    return exportLevel(source, level);
  } catch (const nlohmann::json::exception& e) {
    return errorStatus(StatusCode::ParseError, source.path + ": malformed glTF JSON: " + e.what());
  }
}

Result<ConvertResult> convertScene(const Scene& scene, const ConvertOptions& options) {
  try {
    return convert(scene, options);
  } catch (const nlohmann::json::exception& e) {
    return errorStatus(StatusCode::InvalidArgument, scene.sourcePath + ": malformed glTF JSON: " + e.what());
  }
}

}  // namespace pwmesh
