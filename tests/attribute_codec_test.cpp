// Attributes ride through every level on wedges; seams never crack.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>

#include "pwmesh/attribute_quantizer.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/encoder.h"
#include "pwmesh/lossless_check.h"
#include "pwmesh/position_quantizer.h"
#include "attribute_inputs.h"
#include "test_meshes.h"

namespace pwmesh {
namespace {

struct GltfLikeMesh {
  std::vector<float> positions, normals, uvs;
  std::vector<uint32_t> indices;
  uint32_t vertexCount() const { return static_cast<uint32_t>(positions.size() / 3); }
};

// A torus as glTF exports it: the seam column and row are duplicated with u = 1 and v = 1.
GltfLikeMesh makeSeamedTorus(int ring, int tube) {
  GltfLikeMesh m;
  const float kPi = 3.14159265f, R = 1.0f, r = 0.35f;
  for (int i = 0; i <= ring; ++i)
    for (int j = 0; j <= tube; ++j) {
      const float u = 2 * kPi * float(i % ring) / float(ring), v = 2 * kPi * float(j % tube) / float(tube);
      m.positions.insert(m.positions.end(), {(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
      m.normals.insert(m.normals.end(), {std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)});
      m.uvs.insert(m.uvs.end(), {float(i) / float(ring), float(j) / float(tube)});
    }
  for (int i = 0; i < ring; ++i)
    for (int j = 0; j < tube; ++j) {
      const uint32_t a = uint32_t(i * (tube + 1) + j), b = uint32_t((i + 1) * (tube + 1) + j);
      m.indices.insert(m.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
    }
  return m;
}

// A cube with hard edges: each face has its own vertices and normal.
GltfLikeMesh makeHardCube(int n) {
  GltfLikeMesh m;
  // For each face: outward normal, and two in-plane axes with u x v = normal.
  const float faces[6][3][3] = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                                {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
  for (const auto& f : faces) {
    const uint32_t first = m.vertexCount();
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const float u = float(i) / float(n) * 2 - 1, v = float(j) / float(n) * 2 - 1;
        for (int k = 0; k < 3; ++k) m.positions.push_back(f[0][k] + u * f[1][k] + v * f[2][k]);
        for (int k = 0; k < 3; ++k) m.normals.push_back(f[0][k]);
        m.uvs.insert(m.uvs.end(), {float(i) / float(n), float(j) / float(n)});
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const uint32_t a = first + uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
        m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
      }
  }
  return m;
}

// The subdivided icosahedron (test_meshes.h), textured in two halves by
// the coarse triangle each fine one comes from: the seam runs along coarse
// edges, so the subdivision level carries it (two wedges for a new vertex on
// it) and every other new vertex has one.
GltfLikeMesh makeSeamedSubdivision(int levels) {
  const test::TestMesh mesh = test::makeSubdividedIcosahedron(levels);
  GltfLikeMesh m;
  std::map<std::pair<uint32_t, int>, uint32_t> vertexOf;  // (position, half) -> glTF vertex
  for (uint32_t t = 0; t < mesh.triangleCount(); ++t) {
    // The last split writes coarse triangle i's children at 4i..4i+3, with its corners at 4i[0], (4i+1)[1], (4i+2)[2].
    const uint32_t i = t / 4, corners[3] = {mesh.indices[12 * i], mesh.indices[12 * i + 4], mesh.indices[12 * i + 8]};
    float z = 0;
    for (uint32_t c : corners) z += mesh.positions[3 * size_t(c) + 2];
    const int half = z >= 0 ? 0 : 1;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[3 * t + k];
      auto [it, fresh] = vertexOf.emplace(std::make_pair(v, half), m.vertexCount());
      if (fresh) {
        const float* p = &mesh.positions[3 * size_t(v)];
        const float len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        m.positions.insert(m.positions.end(), p, p + 3);
        m.normals.insert(m.normals.end(), {p[0] / len, p[1] / len, p[2] / len});
        m.uvs.insert(m.uvs.end(), {(p[0] + 1.1f) / 2.2f * 0.5f + 0.5f * float(half), (p[1] + 1.1f) / 2.2f});
      }
      m.indices.push_back(it->second);
    }
  }
  return m;
}

std::vector<AttributeInput> inputsOf(const GltfLikeMesh& m) {
  return {test::normalInput(m.normals.data()), test::texcoordInput(m.uvs.data())};
}

// The source as the codec should reproduce it: welded positions on the grid, quantized attributes.
WedgeGridMesh sourceOf(const GltfLikeMesh& m, const EncodedStream& s) {
  WedgeGridMesh out;
  std::map<std::vector<uint32_t>, uint32_t> weld;
  std::vector<float> welded;
  for (uint32_t v = 0; v < m.vertexCount(); ++v) {
    std::vector<uint32_t> key(3);
    std::memcpy(key.data(), &m.positions[3 * v], 12);
    auto [it, inserted] = weld.emplace(key, uint32_t(welded.size() / 3));
    if (inserted) welded.insert(welded.end(), &m.positions[3 * v], &m.positions[3 * v] + 3);
    out.wedgeVertex.push_back(it->second);
  }
  out.positions = quantizePositions(welded.data(), welded.size() / 3, s.grid);
  out.stride = 4;
  out.wedgeValues.resize(size_t(m.vertexCount()) * 4);
  codec::AttributeDescriptor normal = s.attributes[0], uv = s.attributes[1];
  EXPECT_TRUE(quantizeAttribute(normal, m.normals.data(), m.vertexCount(), out.wedgeValues.data(), 4).isOk());
  EXPECT_TRUE(quantizeAttribute(uv, m.uvs.data(), m.vertexCount(), out.wedgeValues.data() + 2, 4).isOk());
  out.triangles = m.indices;
  return out;
}

WedgeGridMesh decodedOf(const codec::MeshState& mesh) {
  return {mesh.positions, mesh.cornerWedges, mesh.wedgeVertex, mesh.wedgeValues, mesh.attributeStride};
}

// No crack: wherever two triangles share an edge's positions in the source,
// their corners share the position vertex in the decoded level too.
void expectCrackFree(const codec::MeshState& mesh) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t f = 0; f < mesh.triangles.size(); f += 3)
    for (int k = 0; k < 3; ++k) ++directed[{mesh.triangles[f + k], mesh.triangles[f + (k + 1) % 3]}];
  int boundary = 0;
  for (const auto& [e, count] : directed)
    if (!directed.count({e.second, e.first})) ++boundary;
  EXPECT_EQ(boundary, 0) << "a closed source mesh shows an open edge (a crack) at this level";
}

void roundTrip(const GltfLikeMesh& m, bool closed, const char* name) {
  SCOPED_TRACE(name);
  auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), uint32_t(m.indices.size() / 3), {}, inputsOf(m));
  ASSERT_TRUE(s.isOk()) << s.status().message();
  EXPECT_GE(s->levels.size(), 3u);
  codec::StreamDecoder d;
  ASSERT_TRUE(d.decodeBase(s->bytes.data(), s->bytes.size()).isOk());
  for (uint32_t level = 1; level < d.levelCount(); ++level) {
    const uint64_t offset = d.levelOffset(level);
    Status st = d.decodeNext(s->bytes.data() + offset, s->bytes.size() - offset);
    ASSERT_TRUE(st.isOk()) << st.message();
    if (closed) expectCrackFree(d.mesh());
    EXPECT_EQ(d.mesh().wedgeVertex.size() * 4, d.mesh().wedgeValues.size());
  }
  if (closed) expectCrackFree(d.mesh());
  Status same = checkSameWithAttributes(sourceOf(m, *s), decodedOf(d.mesh()));
  EXPECT_TRUE(same.isOk()) << same.message();
  // Decoded normals are unit vectors close to the source's.
  const std::vector<float> normals = d.attributeAsFloat(0);
  ASSERT_EQ(normals.size(), size_t(d.mesh().wedgeCount()) * 3);
  for (size_t w = 0; w < d.mesh().wedgeCount(); ++w) {
    const float len = std::sqrt(normals[3 * w] * normals[3 * w] + normals[3 * w + 1] * normals[3 * w + 1] + normals[3 * w + 2] * normals[3 * w + 2]);
    EXPECT_NEAR(len, 1.0f, 1e-4f);
  }
}

TEST(AttributeCodec, SeamedTorusIsLosslessAndCrackFree) { roundTrip(makeSeamedTorus(48, 24), true, "torus"); }

TEST(AttributeCodec, HardEdgedCubeIsLosslessAndCrackFree) { roundTrip(makeHardCube(12), true, "cube"); }

// A subdivision level with attributes, and a seam along its coarse edges.
TEST(AttributeCodec, SeamedSubdivisionIsLosslessAndCrackFree) {
  const GltfLikeMesh m = makeSeamedSubdivision(3);
  roundTrip(m, true, "seamed subdivision");
  auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), uint32_t(m.indices.size() / 3), {}, inputsOf(m));
  ASSERT_TRUE(s.isOk());
  ASSERT_FALSE(s->levels.empty());
  EXPECT_TRUE(s->levels.back().subdivision) << "the encoder no longer undoes the textured subdivision in one level";
  // The seam's new vertices have a wedge per side: more wedges than vertices are added.
  const uint32_t before = uint32_t(s->levels.size() - 2);
  codec::StreamDecoder d;
  ASSERT_TRUE(d.decodeStream(s->bytes.data(), s->bytes.size(), before).isOk());
  const uint32_t vertices = d.mesh().vertexCount(), wedges = d.mesh().wedgeCount();
  const uint64_t offset = d.levelOffset(before + 1);
  ASSERT_TRUE(d.decodeNext(s->bytes.data() + offset, s->bytes.size() - offset).isOk());
  EXPECT_GT(d.mesh().wedgeCount() - wedges, d.mesh().vertexCount() - vertices);
}

TEST(AttributeCodec, SimplifiesAcrossSeams) {
  // A seam must not stop simplification: the torus gets well below its full size.
  const GltfLikeMesh m = makeSeamedTorus(64, 32);
  auto s = encodeMesh(m.positions.data(), m.vertexCount(), m.indices.data(), uint32_t(m.indices.size() / 3), {}, inputsOf(m));
  ASSERT_TRUE(s.isOk());
  EXPECT_LT(s->levels.front().vertices, 64u * 32u / 8u);
}

}  // namespace
}  // namespace pwmesh
