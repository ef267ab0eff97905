// The Draco baseline: round trips land on the grid positionGrid() predicts,
// Draco keeps every triangle (up to renumbering), and encodeMesh writes what
// the draco_encoder command line writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "pwmesh/draco_baseline.h"
#include "pwmesh/scene_reader.h"
#include "byte_files.h"
#include "test_meshes.h"
#include "test_paths.h"

namespace pwmesh::draco_baseline {
namespace {

using test::TestMesh;

// The same surface with one vertex repeated (a seam, as in glTF) and one far
// vertex no triangle uses: Draco merges the first and still counts the second
// in its bounding box.
TestMesh withRepeatedAndUnusedVertex(TestMesh m) {
  const uint32_t copied = m.indices[1];
  m.positions.insert(m.positions.end(), {m.positions[3 * copied], m.positions[3 * copied + 1], m.positions[3 * copied + 2]});
  m.indices[1] = m.vertexCount() - 1;
  m.positions.insert(m.positions.end(), {4.0f, 4.0f, 4.0f});
  return m;
}

// A shared model's one primitive, vertices in file order.
bool readModel(const std::string& path, TestMesh& out) {
  Result<Scene> scene = readScene(path);
  if (!scene || scene->primitives.size() != 1) return false;
  out.positions = scene->primitives[0].positions;
  out.indices = scene->primitives[0].indices;
  return out.vertexCount() > 0 && out.triangleCount() > 0;
}

using Point = std::array<float, 3>;
using Triangle = std::array<Point, 3>;

// The same triangle whichever corner it starts at; orientation is kept.
Triangle canonical(Triangle t) {
  const auto first = std::min_element(t.begin(), t.end());
  std::rotate(t.begin(), first, t.end());
  return t;
}

// Where positionGrid() says Draco puts each input vertex.
std::vector<Point> predictedPositions(const TestMesh& m, const DracoGrid& grid) {
  std::vector<Point> out(m.vertexCount());
  for (size_t v = 0; v < m.vertexCount(); ++v)
    for (int c = 0; c < 3; ++c)
      out[v][c] = dequantizeCoordinate(grid, c, quantizeCoordinate(grid, c, m.positions[3 * v + c]));
  return out;
}

std::vector<Triangle> sortedTriangles(const std::vector<Point>& points, const std::vector<uint32_t>& indices) {
  std::vector<Triangle> out;
  for (size_t f = 0; f + 2 < indices.size(); f += 3)
    out.push_back(canonical({points[indices[f]], points[indices[f + 1]], points[indices[f + 2]]}));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Point> decodedPoints(const DracoDecoded& d) {
  std::vector<Point> out(d.positions.size() / 3);
  for (size_t v = 0; v < out.size(); ++v) out[v] = {d.positions[3 * v], d.positions[3 * v + 1], d.positions[3 * v + 2]};
  return out;
}

// Decodes `encoded` and checks it against `m` quantized on Draco's grid:
// every decoded position is a predicted grid point, and the triangles, as
// triples of grid points, are the input triangles, orientation included.
void expectRoundTrip(const TestMesh& m, const std::vector<uint8_t>& encoded, int bits) {
  Result<DracoDecoded> decoded = decodeMesh(encoded.data(), encoded.size());
  ASSERT_TRUE(decoded.isOk()) << decoded.status().message();
  std::vector<Point> expected;
  if (bits == 0) {
    expected = decodedPoints(DracoDecoded{m.positions, {}});
  } else {
    Result<DracoGrid> grid = positionGrid(m.positions.data(), m.vertexCount(), bits);
    ASSERT_TRUE(grid.isOk()) << grid.status().message();
    expected = predictedPositions(m, *grid);
  }
  std::vector<Point> sortedExpected = expected;
  std::sort(sortedExpected.begin(), sortedExpected.end());
  const std::vector<Point> got = decodedPoints(*decoded);
  size_t offGrid = 0;
  for (const Point& p : got)
    if (!std::binary_search(sortedExpected.begin(), sortedExpected.end(), p)) ++offGrid;
  EXPECT_EQ(offGrid, 0u) << "decoded positions that are not predicted grid points, of " << got.size();
  EXPECT_EQ(decoded->indices.size(), m.indices.size());
  EXPECT_TRUE(sortedTriangles(got, decoded->indices) == sortedTriangles(expected, m.indices))
      << "the decoded triangles differ from the input triangles";
}

std::vector<uint8_t> mustEncode(const TestMesh& m, const DracoOptions& options) {
  Result<std::vector<uint8_t>> r = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(),
                                              m.triangleCount(), options);
  EXPECT_TRUE(r.isOk()) << r.status().message();
  return r.isOk() ? *r : std::vector<uint8_t>();
}

DracoOptions options(int bits, int level) {
  DracoOptions o;
  o.quantPosition = bits;
  o.compressionLevel = level;
  return o;
}

// Runs Debian's draco_encoder on an OBJ; empty if the tool is not installed.
std::vector<uint8_t> encodeWithCli(const std::string& obj, int bits, int level, const std::string& name) {
  const char* tool = "/usr/bin/draco_encoder";
  if (!std::ifstream(tool)) return {};
  const std::string out = test::tempPath(name + ".drc");
  std::remove(out.c_str());
  const std::string command = std::string(tool) + " -i '" + obj + "' -o '" + out + "' -qp " + std::to_string(bits) +
                              " -cl " + std::to_string(level) + " > /dev/null 2>&1";
  if (std::system(command.c_str()) != 0) return {};
  return test::readBytes(out);
}

void writeObj(const TestMesh& m, const std::string& path) {
  std::ofstream out(path);
  out.precision(std::numeric_limits<float>::max_digits10);
  for (size_t v = 0; v < m.vertexCount(); ++v)
    out << "v " << m.positions[3 * v] << ' ' << m.positions[3 * v + 1] << ' ' << m.positions[3 * v + 2] << '\n';
  for (size_t f = 0; f < m.triangleCount(); ++f)
    out << "f " << m.indices[3 * f] + 1 << ' ' << m.indices[3 * f + 1] + 1 << ' ' << m.indices[3 * f + 2] + 1 << '\n';
}

TEST(DracoBaseline, LinksThePinnedDracoVersion) { EXPECT_EQ(version(), "1.5.5"); }

TEST(DracoGrid, OriginIsTheMinimumAndRangeTheLargestExtent) {
  const std::vector<float> p = {1.0f, -2.0f, 0.5f, 3.0f, 4.0f, 0.75f, 2.0f, 1.0f, 0.25f};
  Result<DracoGrid> grid = positionGrid(p.data(), 3, 11);
  ASSERT_TRUE(grid.isOk());
  EXPECT_EQ(grid->origin[0], 1.0f);
  EXPECT_EQ(grid->origin[1], -2.0f);
  EXPECT_EQ(grid->origin[2], 0.25f);
  EXPECT_EQ(grid->range, 6.0f);  // the y extent
  EXPECT_EQ(grid->bits, 11);
  // The extremes of the largest axis land on 0 and 2^q - 1.
  EXPECT_EQ(quantizeCoordinate(*grid, 1, -2.0f), 0);
  EXPECT_EQ(quantizeCoordinate(*grid, 1, 4.0f), 2047);
  EXPECT_EQ(dequantizeCoordinate(*grid, 1, 2047), 4.0f);
  // Halfway between two steps rounds up: 0.5 steps of 6/2047.
  EXPECT_EQ(quantizeCoordinate(*grid, 0, 1.0f + 3.0f / 2047.0f * 1.0001f), 1);
  EXPECT_EQ(quantizeCoordinate(*grid, 0, 1.0f + 3.0f / 2047.0f * 0.9999f), 0);
}

TEST(DracoGrid, AllEqualPositionsGetAUnitRange) {
  const std::vector<float> p = {5.0f, 5.0f, 5.0f, 5.0f, 5.0f, 5.0f};
  Result<DracoGrid> grid = positionGrid(p.data(), 2, 12);
  ASSERT_TRUE(grid.isOk());
  EXPECT_EQ(grid->range, 1.0f);
  EXPECT_EQ(quantizeCoordinate(*grid, 2, 5.0f), 0);
}

TEST(DracoGrid, RejectsBadInput) {
  const std::vector<float> p = {0.0f, 0.0f, 0.0f, 1.0f, std::nanf(""), 0.0f};
  EXPECT_EQ(positionGrid(p.data(), 2, 12).status().code(), StatusCode::InvalidArgument);
  EXPECT_EQ(positionGrid(p.data(), 1, 0).status().code(), StatusCode::InvalidArgument);
  EXPECT_EQ(positionGrid(p.data(), 1, 31).status().code(), StatusCode::InvalidArgument);
  EXPECT_EQ(positionGrid(p.data(), 0, 12).status().code(), StatusCode::InvalidArgument);
}

TEST(DracoBaseline, SphereRoundTripsOnThePredictedGrid) {
  const TestMesh sphere = test::makeSphere(24, 40);
  for (int bits : {8, 12, 16})
    for (int level : {0, 7, 10}) {
      SCOPED_TRACE("qp " + std::to_string(bits) + " cl " + std::to_string(level));
      expectRoundTrip(sphere, mustEncode(sphere, options(bits, level)), bits);
    }
}

TEST(DracoBaseline, GridRoundTripsOnThePredictedGrid) {
  const TestMesh grid = test::makeGrid(40);
  for (int bits : {10, 12})
    for (int level : {5, 7, 10}) {
      SCOPED_TRACE("qp " + std::to_string(bits) + " cl " + std::to_string(level));
      expectRoundTrip(grid, mustEncode(grid, options(bits, level)), bits);
    }
}

TEST(DracoBaseline, TorusAndNonManifoldMeshesRoundTrip) {
  // Draco splits non-manifold vertices; the triangles must survive that.
  for (const TestMesh& mesh : {test::makeTorus(30, 12), test::makeNonManifoldBook(3, 6)})
    for (int level : {0, 7, 10}) {
      SCOPED_TRACE("cl " + std::to_string(level));
      expectRoundTrip(mesh, mustEncode(mesh, options(12, level)), 12);
    }
}

TEST(DracoBaseline, UnusedVerticesWidenTheGrid) {
  const TestMesh mesh = withRepeatedAndUnusedVertex(test::makeSphere(12, 20));
  Result<DracoGrid> grid = positionGrid(mesh.positions.data(), mesh.vertexCount(), 12);
  ASSERT_TRUE(grid.isOk());
  EXPECT_EQ(grid->range, 5.0f);  // from -1 to the unused vertex at 4
  for (int level : {0, 7, 10}) {
    SCOPED_TRACE("cl " + std::to_string(level));
    expectRoundTrip(mesh, mustEncode(mesh, options(12, level)), 12);
  }
}

TEST(DracoBaseline, UnquantizedPositionsComeBackExactly) {
  const TestMesh sphere = test::makeSphere(10, 16);
  expectRoundTrip(sphere, mustEncode(sphere, options(0, 10)), 0);
}

TEST(DracoBaseline, EncodingIsDeterministic) {
  const TestMesh sphere = test::makeSphere(20, 30);
  EXPECT_EQ(mustEncode(sphere, options(12, 10)), mustEncode(sphere, options(12, 10)));
}

TEST(DracoBaseline, FandiskRoundTripsOnThePredictedGrid) {
  const std::string path = test::sharedModel("fandisk.obj");
  if (path.empty()) GTEST_SKIP() << "fandisk.obj is not in the shared models";
  TestMesh fandisk;
  ASSERT_TRUE(readModel(path, fandisk));
  for (int level : {7, 10}) {
    SCOPED_TRACE("cl " + std::to_string(level));
    const std::vector<uint8_t> encoded = mustEncode(fandisk, options(12, level));
    expectRoundTrip(fandisk, encoded, 12);
    std::printf("[ info ] fandisk qp12 cl%d: %zu bytes, %.2f bpv\n", level, encoded.size(),
                8.0 * static_cast<double>(encoded.size()) / static_cast<double>(fandisk.vertexCount()));
  }
}

// The claim the baseline rests on: the same bytes as draco_encoder -qp -cl.
TEST(DracoBaseline, MatchesTheDracoEncoderCommandLine) {
  if (!std::ifstream("/usr/bin/draco_encoder")) GTEST_SKIP() << "draco_encoder is not installed";
  const TestMesh sphere = withRepeatedAndUnusedVertex(test::makeSphere(24, 40));
  const std::string obj = test::tempPath("draco_baseline_sphere.obj");
  writeObj(sphere, obj);
  for (int level : {0, 3, 5, 7, 10}) {
    SCOPED_TRACE("sphere cl " + std::to_string(level));
    const std::vector<uint8_t> cli = encodeWithCli(obj, 11, level, "draco_baseline_sphere");
    ASSERT_FALSE(cli.empty());
    EXPECT_EQ(mustEncode(sphere, options(11, level)), cli);
  }
  const std::string path = test::sharedModel("fandisk.obj");
  if (path.empty()) return;
  TestMesh fandisk;
  ASSERT_TRUE(readModel(path, fandisk));
  for (int level : {7, 10}) {
    SCOPED_TRACE("fandisk cl " + std::to_string(level));
    const std::vector<uint8_t> cli = encodeWithCli(path, 12, level, "draco_baseline_fandisk");
    ASSERT_FALSE(cli.empty());
    EXPECT_EQ(mustEncode(fandisk, options(12, level)), cli);
  }
}

Primitive primitiveFrom(const TestMesh& m) {
  Primitive p;
  p.positions = m.positions;
  p.indices = m.indices;
  return p;
}

TEST(DracoBaseline, PositionsOnlyPrimitiveIsTheMesh) {
  const TestMesh sphere = test::makeSphere(12, 20);
  Primitive primitive = primitiveFrom(sphere);
  primitive.attributes.push_back({"NORMAL", 3, ComponentType::Float, false, sphere.positions});
  Result<std::vector<uint8_t>> encoded = encodePrimitive(primitive, options(12, 10));  // positionsOnly by default
  ASSERT_TRUE(encoded.isOk()) << encoded.status().message();
  EXPECT_EQ(*encoded, mustEncode(sphere, options(12, 10)));
}

TEST(DracoBaseline, PrimitiveWithAttributesKeepsItsGeometry) {
  const TestMesh sphere = test::makeSphere(16, 24);
  Primitive primitive = primitiveFrom(sphere);
  const size_t n = sphere.vertexCount();
  VertexAttribute texcoord{"TEXCOORD_0", 2, ComponentType::Float, false, {}};
  VertexAttribute color{"COLOR_0", 4, ComponentType::UInt8, true, {}};
  VertexAttribute joints{"JOINTS_0", 4, ComponentType::UInt16, false, {}};
  for (size_t v = 0; v < n; ++v) {
    texcoord.values.insert(texcoord.values.end(), {sphere.positions[3 * v] * 0.5f + 0.5f, sphere.positions[3 * v + 2]});
    color.values.insert(color.values.end(), {static_cast<float>(v % 256) / 255.0f, 0.0f, 1.0f, 1.0f});
    joints.values.insert(joints.values.end(), {static_cast<float>(v % 300), 1.0f, 2.0f, 3.0f});
  }
  primitive.attributes = {{"NORMAL", 3, ComponentType::Float, false, sphere.positions}, texcoord, color, joints};
  DracoOptions withAttributes = options(12, 10);
  withAttributes.positionsOnly = false;
  Result<std::vector<uint8_t>> encoded = encodePrimitive(primitive, withAttributes);
  ASSERT_TRUE(encoded.isOk()) << encoded.status().message();
  EXPECT_GT(encoded->size(), mustEncode(sphere, options(12, 10)).size());
  expectRoundTrip(sphere, *encoded, 12);
}

TEST(DracoBaseline, RejectsBadPrimitiveAttributes) {
  const TestMesh sphere = test::makeSphere(6, 8);
  DracoOptions withAttributes = options(12, 10);
  withAttributes.positionsOnly = false;
  Primitive shortNormals = primitiveFrom(sphere);
  shortNormals.attributes.push_back({"NORMAL", 3, ComponentType::Float, false, {0.0f, 0.0f, 1.0f}});
  EXPECT_EQ(encodePrimitive(shortNormals, withAttributes).status().code(), StatusCode::InvalidArgument);
  Primitive badJoints = primitiveFrom(sphere);
  badJoints.attributes.push_back(
      {"JOINTS_0", 1, ComponentType::UInt8, false, std::vector<float>(sphere.vertexCount(), 256.0f)});
  EXPECT_EQ(encodePrimitive(badJoints, withAttributes).status().code(), StatusCode::InvalidArgument);
}

TEST(DracoBaseline, RejectsBadMeshes) {
  const TestMesh sphere = test::makeSphere(6, 8);
  const auto encodeWith = [&](const TestMesh& m, const DracoOptions& o) {
    return encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount(), o).status().code();
  };
  EXPECT_EQ(encodeWith(sphere, options(31, 10)), StatusCode::InvalidArgument);
  EXPECT_EQ(encodeWith(sphere, options(-1, 10)), StatusCode::InvalidArgument);
  EXPECT_EQ(encodeWith(sphere, options(12, 11)), StatusCode::InvalidArgument);
  TestMesh badIndex = sphere;
  badIndex.indices[4] = static_cast<uint32_t>(sphere.vertexCount());
  EXPECT_EQ(encodeWith(badIndex, options(12, 10)), StatusCode::InvalidArgument);
  TestMesh notFinite = sphere;
  notFinite.positions[7] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(encodeWith(notFinite, options(12, 10)), StatusCode::InvalidArgument);
  TestMesh noTriangles = sphere;
  noTriangles.indices.clear();
  EXPECT_EQ(encodeWith(noTriangles, options(12, 10)), StatusCode::InvalidArgument);
}

TEST(DracoBaseline, RejectsBadStreams) {
  EXPECT_FALSE(decodeMesh(nullptr, 0).isOk());
  const std::vector<uint8_t> garbage(64, 0x5a);
  EXPECT_FALSE(decodeMesh(garbage.data(), garbage.size()).isOk());
  const TestMesh sphere = test::makeSphere(12, 20);
  const std::vector<uint8_t> encoded = mustEncode(sphere, options(12, 10));
  for (size_t keep : {size_t{4}, size_t{16}, encoded.size() / 2}) {
    SCOPED_TRACE("first " + std::to_string(keep) + " bytes");
    EXPECT_FALSE(decodeMesh(encoded.data(), keep).isOk());
  }
}

}  // namespace
}  // namespace pwmesh::draco_baseline
