#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

std::string writePly(const std::string& name, const std::string& bytes) {
  std::string path = test::tempPath("ply_reader_" + name + ".ply");
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// Appends values in either byte order, to build binary PLY bodies.
class Bytes {
 public:
  explicit Bytes(bool bigEndian) : bigEndian_(bigEndian) {}
  template <class T>
  Bytes& put(T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));  // the test machine is little-endian
    if (bigEndian_)
      for (size_t i = 0; i < sizeof(T); ++i) out += char(raw[sizeof(T) - 1 - i]);
    else
      for (size_t i = 0; i < sizeof(T); ++i) out += char(raw[i]);
    return *this;
  }
  std::string out;

 private:
  bool bigEndian_;
};

bool hasWarningContaining(const Scene& scene, const std::string& text) {
  for (const std::string& w : scene.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

const Primitive& onlyPrimitive(const Result<Scene>& scene) {
  EXPECT_TRUE(scene.isOk()) << scene.status().message();
  EXPECT_EQ(scene->primitives.size(), 1u);
  return scene->primitives.at(0);
}

TEST(PlyReader, AsciiWithNormalsColoursUvsAndQuads) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment a unit quad and a triangle\nobj_info nothing\n"
      "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float u\nproperty float v\n"
      "property float quality\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0 1 255 0 0 0 0 0.5\n1 0 0 0 0 1 0 255 0 1 0 0.5\n1 1 0 0 0 1 0 0 255 1 1 0.5\n"
      "0 1 0 0 0 1 51 51 51 0 1 0.5\n"
      // ASCII entries need not be one per line.
      "2 2 2\n 0 0 1 0 0 0 0.25 0.75 0.5\n"
      "4 0 1 2 3\n3 1 4 2\n";
  Result<Scene> scene = readPly(writePly("ascii", text));
  const Primitive& p = onlyPrimitive(scene);
  EXPECT_EQ(scene->format, "ply");
  ASSERT_EQ(p.vertexCount(), 5u);
  EXPECT_EQ(p.positions[12], 2.0f);
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2}));
  // Attributes in the order of their properties.
  ASSERT_EQ(p.attributes.size(), 3u);
  EXPECT_EQ(p.attributes[0].name, "NORMAL");
  EXPECT_EQ(p.attributes[1].name, "COLOR_0");
  EXPECT_EQ(p.attributes[2].name, "TEXCOORD_0");
  const VertexAttribute& color = p.attributes[1];
  EXPECT_EQ(color.sourceType, ComponentType::UInt8);
  EXPECT_TRUE(color.normalized);
  EXPECT_FLOAT_EQ(color.values[0], 1.0f);
  EXPECT_FLOAT_EQ(color.values[9], 0.2f);
  const VertexAttribute& uv = p.attributes[2];
  EXPECT_FLOAT_EQ(uv.values[2 * 4 + 1], 0.25f);  // t = 0.75 -> 1 - 0.75
  EXPECT_FLOAT_EQ(uv.values[2 * 2 + 1], 0.0f);   // t = 1 -> 0
  EXPECT_TRUE(hasWarningContaining(*scene, "quality"));
}

TEST(PlyReader, BigEndianFileInTestData) {
  // tests/data/tetra_be.ply: a tetrahedron with double normals (v - 0.25),
  // uchar colours (64 i, 255 - 64 i, 7), a 'material' element with a list
  // between vertices and faces, and a per-face flags byte.
  Result<Scene> scene = readPly(test::dataPath("tetra_be.ply"));
  const Primitive& p = onlyPrimitive(scene);
  ASSERT_EQ(p.vertexCount(), 4u);
  EXPECT_EQ(p.positions, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}));
  const VertexAttribute* normal = p.findAttribute("NORMAL");
  const VertexAttribute* color = p.findAttribute("COLOR_0");
  ASSERT_NE(normal, nullptr);
  ASSERT_NE(color, nullptr);
  EXPECT_FLOAT_EQ(normal->values[3], 0.75f);
  EXPECT_FLOAT_EQ(normal->values[4], -0.25f);
  EXPECT_FLOAT_EQ(color->values[3 * 3 + 0], 192.0f / 255.0f);
  EXPECT_FLOAT_EQ(color->values[3 * 3 + 1], 63.0f / 255.0f);
  EXPECT_TRUE(hasWarningContaining(*scene, "'material'"));
  EXPECT_TRUE(hasWarningContaining(*scene, "flags"));
}

// One mesh written with every property type, in both byte orders.
std::string allTypesPly(bool bigEndian) {
  std::string header = std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\n"
                       "element vertex 4\nproperty double x\nproperty float32 y\nproperty int16 z\n"
                       "property char c1\nproperty uint8 c2\nproperty short c3\nproperty ushort c4\n"
                       "property int c5\nproperty uint c6\nproperty float64 c7\nproperty list int16 int8 skipped\n"
                       "element edge 1\nproperty int vertex1\nproperty int32 vertex2\n"
                       "element face 1\nproperty uchar before\nproperty list ushort uint32 vertex_index\n"
                       "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  Bytes b(bigEndian);
  const double xs[4] = {0.5, 1.5, -2.25, 3};
  for (int i = 0; i < 4; ++i) {
    b.put(xs[i]).put(float(i)).put(int16_t(-i));
    b.put(int8_t(-1)).put(uint8_t(2)).put(int16_t(-3)).put(uint16_t(4)).put(int32_t(-5)).put(uint32_t(6)).put(7.0);
    b.put(int16_t(i % 2));
    if (i % 2) b.put(int8_t(9));
  }
  b.put(int32_t(0)).put(int32_t(1));
  b.put(uint8_t(1)).put(uint16_t(4)).put(uint32_t(0)).put(uint32_t(1)).put(uint32_t(2)).put(uint32_t(3));
  // Strip 0 1 2 3, restart, 3 2 1.
  b.put(int32_t(8));
  for (int32_t v : {0, 1, 2, 3, -1, 3, 2, 1}) b.put(v);
  return header + b.out;
}

TEST(PlyReader, EveryTypeInBothByteOrdersReadsTheSame) {
  Result<Scene> little = readPly(writePly("types_le", allTypesPly(false)));
  Result<Scene> big = readPly(writePly("types_be", allTypesPly(true)));
  const Primitive& le = onlyPrimitive(little);
  const Primitive& be = onlyPrimitive(big);
  EXPECT_EQ(le.positions, (std::vector<float>{0.5f, 0, 0, 1.5f, 1, -1, -2.25f, 2, -2, 3, 3, -3}));
  EXPECT_EQ(le.positions, be.positions);
  // Face 0 1 2 3 as a fan, then the strips with alternating winding.
  const std::vector<uint32_t> expected = {0, 1, 2, 0, 2, 3, 0, 1, 2, 2, 1, 3, 3, 2, 1};
  EXPECT_EQ(le.indices, expected);
  EXPECT_EQ(be.indices, expected);
  EXPECT_TRUE(hasWarningContaining(*little, "rounded double-precision"));
  EXPECT_TRUE(hasWarningContaining(*little, "'edge'"));
}

TEST(PlyReader, TristripsAloneAreMarkedAsStrips) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n";
  Result<Scene> scene = readPly(writePly("strips", text));
  const Primitive& p = onlyPrimitive(scene);
  EXPECT_EQ(p.sourceMode, 5);
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3}));
}

TEST(PlyReader, RepeatedIndicesAreKeptAndShortFacesDropped) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 0 1\n2 0 1\n3 0 1 2\n";
  Result<Scene> scene = readPly(writePly("short", text));
  EXPECT_EQ(onlyPrimitive(scene).indices, (std::vector<uint32_t>{0, 0, 1, 0, 1, 2}));
  EXPECT_TRUE(hasWarningContaining(*scene, "1 face with fewer than 3"));
}

TEST(PlyReader, HugeCountInATinyFileIsAnErrorNotAnAllocation) {
  std::string path = test::dataPath("huge_count.ply");
  Result<Scene> scene = readPly(path);
  ASSERT_FALSE(scene.isOk());
  EXPECT_EQ(scene.status().code(), StatusCode::Truncated);
  EXPECT_NE(scene.status().message().find("2147483648"), std::string::npos) << scene.status().message();
  EXPECT_EQ(scene.status().message().rfind(path + ": ", 0), 0u);
}

TEST(PlyReader, OutOfRangeIndexMessage) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n";
  std::string path = writePly("range", text);
  Result<Scene> scene = readPly(path);
  ASSERT_FALSE(scene.isOk());
  EXPECT_EQ(scene.status().message(), path + ": face 1 uses vertex 7, but only 3 vertices exist");
}

TEST(PlyReader, BrokenFilesFailCleanly) {
  struct Case {
    const char* name;
    std::string bytes;
    const char* expected;
  };
  const std::string vertexHeader = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string faceHeader = "element face 1\nproperty list uchar int vertex_indices\n";
  Bytes oneVertex(false);
  oneVertex.put(1.0f).put(2.0f);
  const Case cases[] = {
      {"magic", "plx\nformat ascii 1.0\nend_header\n", "not a PLY file"},
      {"no_end", "ply\nformat ascii 1.0\n" + vertexHeader, "no end_header"},
      {"format", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format"},
      {"version", "ply\nformat ascii 2.0\nend_header\n", "version"},
      {"type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flt x\nend_header\n", "unknown property type"},
      {"no_xyz", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", "no x, y and z"},
      {"nan", "ply\nformat ascii 1.0\n" + vertexHeader + faceHeader + "end_header\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {"bad_value", "ply\nformat ascii 1.0\n" + vertexHeader + faceHeader + "end_header\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "'zero'"},
      {"ascii_short", "ply\nformat ascii 1.0\n" + vertexHeader + faceHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "ends inside face 0"},
      {"binary_short", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + oneVertex.out, "12 bytes each"},
      {"no_faces", "ply\nformat ascii 1.0\n" + vertexHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n", "no faces"},
      {"float_index", "ply\nformat ascii 1.0\n" + vertexHeader + "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "non-integer"},
  };
  for (const Case& c : cases) {
    std::string path = writePly(c.name, c.bytes);
    Result<Scene> scene = readPly(path);
    ASSERT_FALSE(scene.isOk()) << c.name;
    const std::string& message = scene.status().message();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(PlyReader, EveryTruncationOfABinaryFileFails) {
  std::ifstream in(test::dataPath("tetra_be.ply"), std::ios::binary);
  std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(readPly(test::dataPath("tetra_be.ply")).isOk());
  for (size_t size = 0; size < whole.size(); ++size) {
    std::string path = writePly("cut", whole.substr(0, size));
    Result<Scene> scene = readPly(path);
    EXPECT_FALSE(scene.isOk()) << "accepted the first " << size << " of " << whole.size() << " bytes";
  }
}

TEST(PlyReader, SharedStanfordBunny) {
  std::string path = test::sharedModel("stanford_bunny.ply");
  if (path.empty()) GTEST_SKIP() << "shared models not available";
  Result<Scene> scene = readPly(path);
  const Primitive& p = onlyPrimitive(scene);
  // The header's counts, read independently of the reader.
  std::ifstream in(path);
  std::string word;
  uint64_t vertices = 0, faces = 0;
  while (in >> word && word != "end_header") {
    if (word != "element") continue;
    std::string name;
    uint64_t count = 0;
    in >> name >> count;
    if (name == "vertex") vertices = count;
    if (name == "face") faces = count;
  }
  EXPECT_EQ(p.vertexCount(), vertices);
  EXPECT_EQ(p.triangleCount(), faces);  // every bunny face is a triangle
  EXPECT_TRUE(hasWarningContaining(*scene, "confidence"));
}

}  // namespace
}  // namespace pwmesh
