// pwmesh info FILE [--json]: what a mesh file holds, primitive by primitive,
// with the topology counts of pwmesh/mesh_stats.h.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "command.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/mesh_stats.h"
#include "pwmesh/scene_reader.h"

namespace pwmesh::cli {
namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
};

const char* componentTypeName(ComponentType type) {
  switch (type) {
    case ComponentType::Int8: return "byte";
    case ComponentType::UInt8: return "unsigned byte";
    case ComponentType::Int16: return "short";
    case ComponentType::UInt16: return "unsigned short";
    case ComponentType::UInt32: return "unsigned int";
    case ComponentType::Float: return "float";
  }
  return "?";
}

// POSITION first (the mesh model keeps it apart), then the others in order.
template <class Fn>
void forEachAttribute(const Primitive& p, Fn fn) {
  fn("POSITION", 3, ComponentType::Float, false);
  for (const VertexAttribute& a : p.attributes) fn(a.name, a.components, a.sourceType, a.normalized);
}

nlohmann::json topologyJson(const MeshTopology& t) {
  return {{"vertices", t.vertices},
          {"edges", t.edges},
          {"components", t.components},
          {"boundaryEdges", t.boundaryEdges},
          {"nonManifoldEdges", t.nonManifoldEdges},
          {"nonManifoldVertices", t.nonManifoldVertices},
          {"isolatedVertices", t.isolatedVertices}};
}

constexpr const char* kProgressiveExtensionName = "EXT_mesh_progressive_wavelet";

// An EXT_mesh_progressive_wavelet primitive's level table, or null.
nlohmann::json progressiveJson(const Scene& scene, const Primitive& p) {
  if (!scene.gltf) return nullptr;
  const nlohmann::json& d = scene.gltf->document;
  nlohmann::json ext;
  try {
    ext = d.value("/meshes"_json_pointer / std::to_string(p.mesh) / "primitives" / std::to_string(p.primitive) /
                                         "extensions" / "EXT_mesh_progressive_wavelet",
                                     nlohmann::json());
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
  if (!ext.is_object() || !ext.contains("levels") || !ext["levels"].is_array()) return nullptr;
  nlohmann::json levels = nlohmann::json::array();
  uint64_t total = 0;
  for (const nlohmann::json& l : ext["levels"]) {
    const uint64_t bytes = l.value("byteLength", uint64_t(0));
    total += bytes;
    levels.push_back({{"vertices", l.value("vertexCount", uint64_t(0))},
                      {"triangles", l.value("triangleCount", uint64_t(0))},
                      {"bytes", bytes},
                      {"error", l.value("error", 0.0)}});
  }
  // What the primitive's plain accessors hold: the base level, the full mesh, or no data.
  std::string fallback = "none";
  try {
    const nlohmann::json& position = d.at("accessors").at(d.at("meshes").at(size_t(p.mesh)).at("primitives").at(size_t(p.primitive))
                                                             .at("attributes").at("POSITION").get<size_t>());
    const uint64_t count = position.value("count", uint64_t(0));
    if (position.contains("bufferView"))
      fallback = !levels.empty() && count == levels.back()["vertices"].get<uint64_t>() ? "full" : "base";
  } catch (const nlohmann::json::exception&) {
    fallback = "?";
  }
  return {{"levels", levels}, {"bytes", total}, {"fallback", fallback}};
}

nlohmann::json sceneJson(const Scene& scene) {
  nlohmann::json primitives = nlohmann::json::array();
  for (const Primitive& p : scene.primitives) {
    MeshStats s = computeMeshStats(p);
    nlohmann::json attributes = nlohmann::json::array();
    forEachAttribute(p, [&](const std::string& name, int components, ComponentType type, bool normalized) {
      attributes.push_back({{"name", name},
                            {"components", components},
                            {"componentType", static_cast<uint32_t>(type)},
                            {"normalized", normalized}});
    });
    nlohmann::json bbox = nullptr;
    if (s.hasBounds) bbox = {{"min", s.boundsMin}, {"max", s.boundsMax}};
    primitives.push_back({{"mesh", p.mesh},
                          {"primitive", p.primitive},
                          {"vertices", s.vertices},
                          {"triangles", s.triangles},
                          {"attributes", attributes},
                          {"bbox", bbox},
                          {"edges", s.topology.edges},
                          {"components", s.topology.components},
                          {"boundaryEdges", s.topology.boundaryEdges},
                          {"nonManifoldEdges", s.topology.nonManifoldEdges},
                          {"nonManifoldVertices", s.topology.nonManifoldVertices},
                          {"isolatedVertices", s.topology.isolatedVertices},
                          {"degenerateTriangles", s.degenerateTriangles},
                          {"duplicatePositions", s.duplicatePositions},
                          {"invalidTriangles", s.invalidTriangles},
                          {"welded", topologyJson(s.welded)}});
    if (nlohmann::json progressive = progressiveJson(scene, p); !progressive.is_null()) primitives.back()["progressive"] = progressive;
  }
  return {{"file", scene.sourcePath},
          {"format", scene.format},
          {"primitives", primitives},
          {"warnings", scene.warnings}};
}

std::string plural(uint64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string topologyLine(const MeshTopology& t) {
  return plural(t.components, "component", "components") + ", " + plural(t.edges, "edge", "edges") + ", " +
         plural(t.boundaryEdges, "boundary edge", "boundary edges") + ", " +
         plural(t.nonManifoldEdges, "non-manifold edge", "non-manifold edges") + ", " +
         plural(t.nonManifoldVertices, "non-manifold vertex", "non-manifold vertices");
}

std::string sceneText(const Scene& scene) {
  std::ostringstream out;
  out << scene.sourcePath << " (" << scene.format << "): " << plural(scene.primitives.size(), "primitive", "primitives") << "\n";
  for (const Primitive& p : scene.primitives) {
    MeshStats s = computeMeshStats(p);
    out << "mesh " << p.mesh << ", primitive " << p.primitive << ": " << plural(s.vertices, "vertex", "vertices") << ", "
        << plural(s.triangles, "triangle", "triangles") << "\n";
    out << "  attributes:";
    const char* sep = " ";
    forEachAttribute(p, [&](const std::string& name, int components, ComponentType type, bool normalized) {
      out << sep << name << " (" << components << " x " << componentTypeName(type) << (normalized ? ", normalized" : "") << ")";
      sep = ", ";
    });
    out << "\n";
    const nlohmann::json progressive = progressiveJson(scene, p);
    if (!progressive.is_null()) {
      out << "  " << kProgressiveExtensionName << ": " << plural(progressive["levels"].size(), "level", "levels") << ", "
          << progressive["bytes"].get<uint64_t>() << " bytes, fallback " << progressive["fallback"].get<std::string>()
          << "\n";
      for (size_t k = 0; k < progressive["levels"].size(); ++k) {
        const nlohmann::json& l = progressive["levels"][k];
        out << "    level " << k << ": " << plural(l["vertices"].get<uint64_t>(), "vertex", "vertices")
            << ", " << plural(l["triangles"].get<uint64_t>(), "triangle", "triangles") << ", " << l["bytes"].get<uint64_t>()
            << " bytes, error " << l["error"].get<double>() << "\n";
      }
    }
    // Without fallback data the accessors read as zeros: no geometry to describe.
    if (!progressive.is_null() && progressive["fallback"] == "none") continue;
    if (s.hasBounds) {
      out << "  bbox: min (" << s.boundsMin[0] << ", " << s.boundsMin[1] << ", " << s.boundsMin[2] << "), max ("
          << s.boundsMax[0] << ", " << s.boundsMax[1] << ", " << s.boundsMax[2] << ")\n";
    }
    out << "  topology: " << topologyLine(s.topology) << "\n";
    out << "  defects: " << plural(s.degenerateTriangles, "degenerate triangle", "degenerate triangles") << ", "
        << plural(s.duplicatePositions, "duplicate position", "duplicate positions") << ", "
        << plural(s.topology.isolatedVertices, "isolated vertex", "isolated vertices");
    if (s.invalidTriangles) out << ", " << plural(s.invalidTriangles, "triangle", "triangles") << " with an invalid index";
    out << "\n";
    if (s.duplicatePositions) {
      out << "  welded by position (" << plural(s.welded.vertices, "vertex", "vertices") << "): " << topologyLine(s.welded) << "\n";
    }
  }
  if (!scene.warnings.empty()) {
    out << "warnings:\n";
    for (const std::string& w : scene.warnings) out << "  " << w << "\n";
  }
  return out.str();
}

}  // namespace

void addInfoCommand(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info", "Describe a mesh file: primitives, attributes, bounds and topology");
  cmd->add_option("file", options->file, "an .obj, .ply, .off, .gltf or .glb file")->required();
  cmd->add_flag("--json", options->json, "print one JSON object instead of text");
  cmd->callback([options, &ctx]() {
    Result<Scene> scene = readScene(options->file);
    if (!scene) {
      // One line, whatever the reader (or a library under it) wrote.
      std::string message = scene.status().message();
      for (char& c : message)
        if (c == '\n' || c == '\r') c = ' ';
      fail(ctx, message);
      return;
    }
    if (options->json) {
      // Paths and names may hold invalid UTF-8; replace rather than throw.
      std::cout << sceneJson(*scene).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    } else {
      std::cout << sceneText(*scene);
    }
  });
}

}  // namespace pwmesh::cli
