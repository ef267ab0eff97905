// Small meshes generated in code, for codec tests that need no files.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace pwmesh::test {

struct TestMesh {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  uint32_t vertexCount() const { return static_cast<uint32_t>(positions.size() / 3); }
  uint32_t triangleCount() const { return static_cast<uint32_t>(indices.size() / 3); }
  void append(const TestMesh& other) {
    const uint32_t base = vertexCount();
    positions.insert(positions.end(), other.positions.begin(), other.positions.end());
    for (uint32_t i : other.indices) indices.push_back(base + i);
  }
};

// An open grid of (n+1) x (n+1) vertices in the z = 0 plane, with a gentle bump.
inline TestMesh makeGrid(int n, float bump = 0.1f) {
  TestMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float x = float(i) / float(n), y = float(j) / float(n);
      m.positions.insert(m.positions.end(), {x, y, bump * std::sin(3.0f * x) * std::cos(2.0f * y)});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  return m;
}

// A closed torus with `ring` x `tube` vertices.
inline TestMesh makeTorus(int ring, int tube, float R = 1.0f, float r = 0.35f) {
  TestMesh m;
  const float kPi = 3.14159265f;
  for (int i = 0; i < ring; ++i)
    for (int j = 0; j < tube; ++j) {
      const float u = 2 * kPi * float(i) / float(ring), v = 2 * kPi * float(j) / float(tube);
      m.positions.insert(m.positions.end(),
                         {(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  for (int i = 0; i < ring; ++i)
    for (int j = 0; j < tube; ++j) {
      const uint32_t a = uint32_t(i * tube + j), b = uint32_t(((i + 1) % ring) * tube + j);
      const uint32_t c = uint32_t(((i + 1) % ring) * tube + (j + 1) % tube), d = uint32_t(i * tube + (j + 1) % tube);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  return m;
}

// A closed sphere: latitude/longitude with poles (irregular valences at the poles).
inline TestMesh makeSphere(int stacks, int slices, float radius = 1.0f) {
  TestMesh m;
  const float kPi = 3.14159265f;
  m.positions = {0, 0, radius};  // (insert into the empty vector trips a false GCC 12 stringop-overflow)
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const float t = kPi * float(i) / float(stacks), p = 2 * kPi * float(j) / float(slices);
      m.positions.insert(m.positions.end(), {radius * std::sin(t) * std::cos(p), radius * std::sin(t) * std::sin(p), radius * std::cos(t)});
    }
  m.positions.insert(m.positions.end(), {0, 0, -radius});
  const uint32_t south = uint32_t(1 + (stacks - 1) * slices);
  auto ringVertex = [&](int i, int j) { return uint32_t(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) m.indices.insert(m.indices.end(), {0, ringVertex(1, j), ringVertex(1, j + 1)});
  for (int i = 1; i < stacks - 1; ++i)
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = ringVertex(i, j), b = ringVertex(i + 1, j), c = ringVertex(i + 1, j + 1), d = ringVertex(i, j + 1);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  for (int j = 0; j < slices; ++j) m.indices.insert(m.indices.end(), {south, ringVertex(stacks - 1, j + 1), ringVertex(stacks - 1, j)});
  return m;
}

// Several fans of triangles sharing one edge: a non-manifold "book" of pages,
// each page a small grid so that there is something to simplify around it.
inline TestMesh makeNonManifoldBook(int pages, int n) {
  TestMesh m;
  const float kPi = 3.14159265f;
  // The spine runs along x from 0 to 1 and is shared by every page.
  for (int i = 0; i <= n; ++i) m.positions.insert(m.positions.end(), {float(i) / float(n), 0, 0});
  for (int p = 0; p < pages; ++p) {
    const float angle = 2 * kPi * float(p) / float(pages);
    const uint32_t first = static_cast<uint32_t>(m.positions.size() / 3);
    for (int j = 1; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const float r = float(j) / float(n);
        m.positions.insert(m.positions.end(), {float(i) / float(n), r * std::cos(angle), r * std::sin(angle)});
      }
    auto vertex = [&](int i, int j) { return j == 0 ? uint32_t(i) : first + uint32_t((j - 1) * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const uint32_t a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
      }
  }
  return m;
}

}  // namespace pwmesh::test
