#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pwmesh/mesh_stats.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

Primitive makePrimitive(std::vector<float> positions, std::vector<uint32_t> indices) {
  Primitive p;
  p.positions = std::move(positions);
  p.indices = std::move(indices);
  return p;
}

int64_t euler(const MeshTopology& t, uint64_t triangles) { return int64_t(t.vertices) - int64_t(t.edges) + int64_t(triangles); }

TEST(MeshStats, ClosedTetrahedron) {
  MeshStats s = computeMeshStats(makePrimitive({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}));
  EXPECT_EQ(s.vertices, 4u);
  EXPECT_EQ(s.triangles, 4u);
  EXPECT_EQ(s.topology.edges, 6u);
  EXPECT_EQ(s.topology.components, 1u);
  EXPECT_EQ(s.topology.boundaryEdges, 0u);
  EXPECT_EQ(s.topology.nonManifoldEdges, 0u);
  EXPECT_EQ(s.topology.nonManifoldVertices, 0u);
  EXPECT_EQ(s.degenerateTriangles, 0u);
  EXPECT_EQ(euler(s.topology, s.triangles), 2);
  ASSERT_TRUE(s.hasBounds);
  EXPECT_EQ(s.boundsMin, (std::array<float, 3>{0, 0, 0}));
  EXPECT_EQ(s.boundsMax, (std::array<float, 3>{1, 1, 1}));
}

TEST(MeshStats, GridIsADiskWithItsBoundary) {
  const uint32_t n = 40;  // n x n squares, two triangles each
  Primitive p;
  for (uint32_t y = 0; y <= n; ++y)
    for (uint32_t x = 0; x <= n; ++x) p.positions.insert(p.positions.end(), {float(x), float(y), 0});
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      p.indices.insert(p.indices.end(), {a, b, d, a, d, c});
    }
  MeshStats s = computeMeshStats(p);
  EXPECT_EQ(s.topology.boundaryEdges, 4u * n);
  EXPECT_EQ(s.topology.edges, 2u * n * (n + 1) + n * n);
  EXPECT_EQ(euler(s.topology, s.triangles), 1);
  EXPECT_EQ(s.topology.components, 1u);
  EXPECT_EQ(s.topology.nonManifoldVertices, 0u);
  EXPECT_EQ(s.duplicatePositions, 0u);
}

TEST(MeshStats, IsolatedVerticesAreComponentsOfTheirOwn) {
  // Two separate triangles and one vertex no triangle uses.
  MeshStats s = computeMeshStats(makePrimitive({0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 6, 0, 0, 5, 1, 0, 9, 9, 9}, {0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(s.topology.components, 3u);
  EXPECT_EQ(s.topology.isolatedVertices, 1u);
  EXPECT_EQ(s.topology.boundaryEdges, 6u);
  EXPECT_EQ(s.boundsMax, (std::array<float, 3>{9, 9, 9}));
}

TEST(MeshStats, ThreeTrianglesOnOneEdgeMakeANonManifoldEdge) {
  MeshStats s = computeMeshStats(makePrimitive({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1}, {0, 1, 2, 1, 0, 3, 0, 1, 4}));
  EXPECT_EQ(s.topology.nonManifoldEdges, 1u);
  EXPECT_EQ(s.topology.boundaryEdges, 6u);
  EXPECT_EQ(s.topology.edges, 7u);
  EXPECT_EQ(s.topology.nonManifoldVertices, 0u);
}

TEST(MeshStats, BowTieVertexIsNonManifold) {
  // Two triangles that share only vertex 0.
  MeshStats s = computeMeshStats(makePrimitive({0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0}, {0, 1, 2, 0, 3, 4}));
  EXPECT_EQ(s.topology.nonManifoldVertices, 1u);
  EXPECT_EQ(s.topology.components, 1u);
  EXPECT_EQ(s.topology.nonManifoldEdges, 0u);

  // A closed fan around vertex 0 (an octahedron's top) is a single fan.
  MeshStats fan = computeMeshStats(makePrimitive({0, 0, 1, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0}, {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1}));
  EXPECT_EQ(fan.topology.nonManifoldVertices, 0u);
  EXPECT_EQ(fan.topology.boundaryEdges, 4u);
}

TEST(MeshStats, DegenerateTriangles) {
  // Repeated index, zero area with distinct collinear corners, and a good one.
  MeshStats s = computeMeshStats(makePrimitive({0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0}, {0, 0, 1, 0, 1, 2, 0, 1, 3}));
  EXPECT_EQ(s.degenerateTriangles, 2u);
  // The repeated-index triangle adds no edge; the collinear one does.
  EXPECT_EQ(s.topology.edges, 5u);
}

TEST(MeshStats, DuplicatePositionsAndWelding) {
  // A square cut along its diagonal, with the diagonal's vertices doubled
  // (as a UV seam would), plus -0 against +0.
  std::vector<float> pos = {0, 0, 0, 1, 0, 0, 1, 1, 0, /*copies*/ 0, 0, 0, 1, 1, -0.0f, /*last*/ 0, 1, 0};
  MeshStats s = computeMeshStats(makePrimitive(pos, {0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(s.duplicatePositions, 2u);
  EXPECT_EQ(s.topology.components, 2u);
  EXPECT_EQ(s.topology.boundaryEdges, 6u);
  EXPECT_EQ(s.welded.vertices, 4u);
  EXPECT_EQ(s.welded.components, 1u);
  EXPECT_EQ(s.welded.boundaryEdges, 4u);
  EXPECT_EQ(s.welded.edges, 5u);
}

TEST(MeshStats, InvalidIndicesAreSkippedNotRead) {
  MeshStats s = computeMeshStats(makePrimitive({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2, 0, 1, 99}));
  EXPECT_EQ(s.invalidTriangles, 1u);
  EXPECT_EQ(s.topology.edges, 3u);
  EXPECT_EQ(s.triangles, 2u);
}

TEST(MeshStats, EmptyPrimitive) {
  MeshStats s = computeMeshStats(Primitive{});
  EXPECT_FALSE(s.hasBounds);
  EXPECT_EQ(s.topology.components, 0u);
}

// The manifest's notes describe each model's topology in words ("closed",
// "223 boundary edges", "1113 unreferenced vertices", "Euler char 1110").
// The manifest counts components over faces only and leaves out unreferenced
// vertices; a file whose faces split positions (OBJ with vt) is compared
// after welding, which recovers its v lines.
TEST(MeshStats, SharedModelsMatchTheManifestNotes) {
  std::string manifest = test::sharedModel("manifest.tsv");
  if (manifest.empty()) GTEST_SKIP() << "shared models not available";
  std::ifstream in(manifest);
  std::string line;
  std::getline(in, line);  // header
  int checked = 0;
  // The number written just before `phrase` ("223 boundary edges"), or
  // just after it when it ends in a space ("Euler char -2").
  auto count = [](const std::string& note, const std::string& phrase, int64_t& out) {
    size_t at = note.find(phrase);
    if (at == std::string::npos) return false;
    size_t begin, end;
    if (phrase.back() == ' ') {
      begin = end = at + phrase.size();
      if (end < note.size() && note[end] == '-') ++end;
      while (end < note.size() && std::isdigit(static_cast<unsigned char>(note[end]))) ++end;
    } else {
      if (at < 2 || note[at - 1] != ' ') return false;
      end = at - 1;
      begin = end;
      while (begin > 0 && std::isdigit(static_cast<unsigned char>(note[begin - 1]))) --begin;
    }
    if (begin == end) return false;
    out = std::stoll(note.substr(begin, end - begin));
    return true;
  };
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream fields(line);
    for (std::string c; std::getline(fields, c, '\t');) cols.push_back(c);
    if (cols.size() < 9) continue;
    const std::string format = cols[1].substr(0, 3);
    if (format != "OBJ" && format != "PLY" && format != "OFF") continue;
    std::string path = test::sharedModel(cols[0]);
    if (path.empty()) continue;
    Result<Scene> scene = readScene(path);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    ASSERT_EQ(scene->primitives.size(), 1u);
    const Primitive& p = scene->primitives[0];
    MeshStats s = computeMeshStats(p);
    const MeshTopology& t = p.attributes.empty() ? s.topology : s.welded;
    const std::string note = cols[8].substr(cols[8].rfind('|') == std::string::npos ? 0 : cols[8].find('|'));
    SCOPED_TRACE(cols[0] + ": " + note);
    int64_t value = 0;
    if (note.find("| closed") != std::string::npos) {
      EXPECT_EQ(t.boundaryEdges, 0u);
    }
    if (count(note, "boundary edges", value)) {
      EXPECT_EQ(int64_t(t.boundaryEdges), value);
    }
    EXPECT_EQ(int64_t(t.isolatedVertices), count(note, "unreferenced vertices", value) ? value : 0);
    EXPECT_EQ(int64_t(t.nonManifoldVertices), count(note, "non-manifold (pinched) vertices", value) ? value : 0);
    if (count(note, "connected component", value)) {
      EXPECT_EQ(int64_t(t.components - t.isolatedVertices), value);
    }
    if (count(note, "Euler char ", value)) {
      EXPECT_EQ(euler(t, s.triangles), value);
    }
    EXPECT_EQ(t.nonManifoldEdges, 0u);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace pwmesh
