// pwmesh distance A B — the Metro-style surface distance between two meshes
// (see pwmesh/surface_distance.h for exactly what is measured).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.h"
#include "pwmesh/scene_reader.h"
#include "pwmesh/surface_distance.h"

namespace pwmesh::cli {
namespace {

// Every primitive of a scene as one triangle soup, which is what the metric
// compares: the surface, whatever its split into primitives.
struct MergedMesh {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  TriangleMeshView view() const {
    return {positions.data(), positions.size() / 3, indices.data(), indices.size() / 3};
  }
};

Result<MergedMesh> readMerged(const std::string& path) {
  Result<Scene> scene = readScene(path);
  if (!scene) {
    const std::string& message = scene.status().message();
    if (message.find(path) != std::string::npos) return scene.status();
    return scene.status().withContext(path);
  }
  MergedMesh mesh;
  for (const Primitive& p : scene->primitives) {
    const uint64_t base = mesh.positions.size() / 3;
    if (base + p.vertexCount() > UINT32_MAX)
      return errorStatus(StatusCode::LimitExceeded, path + ": more than 2^32 - 1 vertices in all primitives");
    for (uint32_t i : p.indices) {
      if (i >= p.vertexCount())
        return errorStatus(StatusCode::Corrupt, path + ": primitive " + std::to_string(p.primitive) + " of mesh " +
                                                    std::to_string(p.mesh) + " has an index out of range");
      mesh.indices.push_back(static_cast<uint32_t>(base + i));
    }
    mesh.positions.insert(mesh.positions.end(), p.positions.begin(), p.positions.end());
  }
  PWMESH_RETURN_IF_ERROR(validateTriangleMesh(mesh.view()).withContext(path));
  return mesh;
}

nlohmann::ordered_json directedJson(const DirectedDistance& d) {
  return {{"min", d.min},   {"max", d.max},         {"mean", d.mean},
          {"rms", d.rms},   {"samples", d.samples}, {"vertexSamples", d.vertexSamples},
          {"areaSamples", d.areaSamples}};
}

void printDirected(const char* label, const DirectedDistance& d) {
  std::printf("%s: %llu samples (%llu vertices + %llu on faces)  min %.9g  max %.9g  mean %.9g  rms %.9g\n", label,
              static_cast<unsigned long long>(d.samples), static_cast<unsigned long long>(d.vertexSamples),
              static_cast<unsigned long long>(d.areaSamples), d.min, d.max, d.mean, d.rms);
}

}  // namespace

void addDistanceCommand(CLI::App& app, Context& ctx) {
  struct Options {
    std::string a, b;
    bool json = false;
    uint64_t samples = 0;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "distance",
      "Metro-style surface distance between two meshes: symmetric Hausdorff and RMS, "
      "absolute and divided by the bounding-box diagonal of A");
  cmd->add_option("A", options->a, "first mesh (OBJ, PLY, OFF, glTF); its bounding box gives diag")->required();
  cmd->add_option("B", options->b, "second mesh")->required();
  cmd->add_flag("--json", options->json, "print one JSON object instead of text");
  cmd->add_option("--samples", options->samples,
                  "area samples per direction, on top of the vertices "
                  "(default: 10 per triangle of the sampled mesh, at least 100000)")
      ->check(CLI::Range(uint64_t(1), kMaxAreaSamples));
  cmd->callback([&ctx, options]() {
    Result<MergedMesh> a = readMerged(options->a);
    if (!a) return fail(ctx, a.status().message());
    Result<MergedMesh> b = readMerged(options->b);
    if (!b) return fail(ctx, b.status().message());
    SurfaceDistanceOptions distanceOptions;
    distanceOptions.areaSamples = options->samples;
    Result<SurfaceDistance> r = surfaceDistance(a->view(), b->view(), distanceOptions);
    if (!r) return fail(ctx, "distance: " + r.status().message());
    if (options->json) {
      nlohmann::ordered_json out = {{"rms", r->rms},
                            {"hausdorff", r->hausdorff},
                            {"rmsDiag", r->rmsDiag},
                            {"hausdorffDiag", r->hausdorffDiag},
                            {"samples", r->samples},
                            {"diag", r->diag},
                            {"aToB", directedJson(r->aToB)},
                            {"bToA", directedJson(r->bToA)}};
      std::cout << out.dump() << "\n";
      return;
    }
    printDirected("A -> B", r->aToB);
    printDirected("B -> A", r->bToA);
    std::printf("hausdorff %.9g  (%.6e of diag)\n", r->hausdorff, r->hausdorffDiag);
    std::printf("rms       %.9g  (%.6e of diag)\n", r->rms, r->rmsDiag);
    std::printf("diag      %.9g  (bounding box of A)\n", r->diag);
  });
}

}  // namespace pwmesh::cli
