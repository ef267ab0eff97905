// Small meshes generated in code, for codec tests that need no files.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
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

// An icosahedron split 1:4 `levels` times, on a bumpy sphere: the mesh a
// subdivision modeller outputs. Each split's new vertices are appended after
// the old ones, so vertices [firstAdded, vertexCount) are the last split's.
inline TestMesh makeSubdividedIcosahedron(int levels, uint32_t* firstAdded = nullptr) {
  const float t = 1.618034f;
  std::vector<float> p = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
                          0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
  std::vector<uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                             3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  uint32_t first = 0;
  for (int level = 0; level < levels; ++level) {
    first = static_cast<uint32_t>(p.size() / 3);
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoint;
    auto mid = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const uint32_t v = static_cast<uint32_t>(p.size() / 3);
      for (int k = 0; k < 3; ++k) p.push_back((p[3 * size_t(a) + k] + p[3 * size_t(b) + k]) / 2);
      midpoint.emplace(key, v);
      return v;
    };
    std::vector<uint32_t> finer;
    for (size_t i = 0; i < f.size(); i += 3) {
      const uint32_t a = f[i], b = f[i + 1], c = f[i + 2], ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      finer.insert(finer.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    f.swap(finer);
    // On the sphere after every split, as Loop-like modellers smooth.
    for (size_t v = 0; v < p.size(); v += 3) {
      const float len = std::sqrt(p[v] * p[v] + p[v + 1] * p[v + 1] + p[v + 2] * p[v + 2]);
      for (int k = 0; k < 3; ++k) p[v + size_t(k)] /= len;
    }
  }
  TestMesh m;
  m.indices = f;
  for (size_t v = 0; v < p.size(); v += 3) {
    const float r = 1.0f + 0.05f * std::sin(3.0f * p[v]) * std::cos(2.0f * p[v + 1]);
    m.positions.insert(m.positions.end(), {r * p[v], r * p[v + 1], r * p[v + 2]});
  }
  if (firstAdded) *firstAdded = first;
  return m;
}

// The subdivided icosahedron with `flips` of its edges flipped, spread over
// the mesh: where a flip breaks the 1:4 pattern, the midpoints around it no
// longer make up the split of a coarse triangle (the encoder's misfits).
inline TestMesh makeFlippedSubdivision(int levels, int flips) {
  TestMesh m = makeSubdividedIcosahedron(levels);
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> triangleOf;  // directed edge -> triangle
  for (uint32_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) triangleOf[{m.indices[3 * t + k], m.indices[3 * t + (k + 1) % 3]}] = t;
  std::vector<uint8_t> touched(m.triangleCount(), 0);
  for (int i = 0, done = 0; done < flips && i < 4 * flips; ++i) {
    const uint32_t t = uint32_t(i) * 97u % m.triangleCount();
    const uint32_t u = m.indices[3 * t], v = m.indices[3 * t + 1], x = m.indices[3 * t + 2];
    auto other = triangleOf.find({v, u});
    if (other == triangleOf.end() || touched[t] || touched[other->second]) continue;
    const uint32_t o = other->second;
    uint32_t y = 0;
    for (int k = 0; k < 3; ++k)
      if (m.indices[3 * o + k] != u && m.indices[3 * o + k] != v) y = m.indices[3 * o + k];
    if (triangleOf.count({x, y}) || triangleOf.count({y, x})) continue;  // the flipped edge exists already
    // (u v x), (v u y) -> (x u y), (y v x)
    const uint32_t first[3] = {x, u, y}, second[3] = {y, v, x};
    for (int k = 0; k < 3; ++k) {
      m.indices[3 * t + k] = first[k];
      m.indices[3 * o + k] = second[k];
    }
    touched[t] = touched[o] = 1;
    ++done;
  }
  return m;
}

}  // namespace pwmesh::test
