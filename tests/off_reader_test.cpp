#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

std::string writeOff(const std::string& name, const std::string& text) {
  std::string path = test::tempPath("off_reader_" + name + ".off");
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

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

TEST(OffReader, PlainOffWithCommentsAndAQuad) {
  const std::string text =
      "# leading comment\nOFF\n# counts next\n4 2 5 # trailing\n0 0 0\n1 0 0  # a comment after data\n\n"
      "1 1 0\r\n0 1 0\n4 0 1 2 3\n# between faces\n3 0 2 1\n";
  Result<Scene> scene = readOff(writeOff("plain", text));
  const Primitive& p = onlyPrimitive(scene);
  EXPECT_EQ(scene->format, "off");
  EXPECT_EQ(p.positions, (std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}));
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 2, 1}));
  EXPECT_TRUE(p.attributes.empty());
  EXPECT_TRUE(scene->warnings.empty());
}

TEST(OffReader, CountsOnTheHeaderLineAndNoEdgeCount) {
  Result<Scene> scene = readOff(writeOff("sameline", "OFF 3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(onlyPrimitive(scene).triangleCount(), 1u);
}

TEST(OffReader, CoffFromTestDataHasByteColours) {
  Result<Scene> scene = readOff(test::dataPath("pyramid.coff"));
  const Primitive& p = onlyPrimitive(scene);
  ASSERT_EQ(p.vertexCount(), 5u);
  // The quad base is fanned into 2 triangles, plus 4 sides.
  ASSERT_EQ(p.triangleCount(), 6u);
  EXPECT_EQ(std::vector<uint32_t>(p.indices.begin(), p.indices.begin() + 6), (std::vector<uint32_t>{3, 2, 1, 3, 1, 0}));
  const VertexAttribute* color = p.findAttribute("COLOR_0");
  ASSERT_NE(color, nullptr);
  EXPECT_EQ(color->components, 4);
  EXPECT_EQ(color->sourceType, ComponentType::UInt8);
  EXPECT_TRUE(color->normalized);
  EXPECT_FLOAT_EQ(color->values[0], 1.0f);
  EXPECT_FLOAT_EQ(color->values[4 * 4 + 1], 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(color->values[4 * 4 + 3], 1.0f);
  EXPECT_EQ(p.positions[4 * 3 + 2], 1.0f);
  EXPECT_TRUE(hasWarningContaining(*scene, "colours (values after the indices) of 1 face"));
}

TEST(OffReader, FloatColoursWithoutAlpha) {
  Result<Scene> scene = readOff(writeOff("floatcolour", "COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 0 0.5 0\n0 1 0 0 0 1\n3 0 1 2\n"));
  const VertexAttribute* color = onlyPrimitive(scene).findAttribute("COLOR_0");
  ASSERT_NE(color, nullptr);
  EXPECT_EQ(color->components, 3);
  EXPECT_EQ(color->sourceType, ComponentType::Float);
  EXPECT_EQ(color->values, (std::vector<float>{1, 0, 0, 0, 0.5f, 0, 0, 0, 1}));
}

TEST(OffReader, NormalsColoursAndTexcoordsInGeomviewOrder) {
  // STCNOFF: x y z, nx ny nz, r g b a, s t.
  const std::string text = "STCNOFF\n3 1 0\n0 0 0 0 0 1 1 0 0 1 0 0\n1 0 0 0 0 1 0 1 0 1 1 0\n0 1 0 0 0 1 0 0 1 0.5 0 1\n3 0 1 2\n";
  Result<Scene> scene = readOff(writeOff("stcn", text));
  const Primitive& p = onlyPrimitive(scene);
  ASSERT_EQ(p.attributes.size(), 3u);
  EXPECT_EQ(p.attributes[0].name, "NORMAL");
  EXPECT_EQ(p.attributes[1].name, "COLOR_0");
  EXPECT_EQ(p.attributes[2].name, "TEXCOORD_0");
  EXPECT_FLOAT_EQ(p.attributes[0].values[2], 1.0f);
  EXPECT_FLOAT_EQ(p.attributes[1].values[2 * 4 + 3], 0.5f);
  EXPECT_FLOAT_EQ(p.attributes[2].values[2 * 2 + 1], 0.0f);  // t = 1 -> 0
  EXPECT_FLOAT_EQ(p.attributes[2].values[0 * 2 + 1], 1.0f);  // t = 0 -> 1

  Result<Scene> noff = readOff(writeOff("noff", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"));
  ASSERT_NE(onlyPrimitive(noff).findAttribute("NORMAL"), nullptr);
  Result<Scene> stoff = readOff(writeOff("stoff", "STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n"));
  ASSERT_NE(onlyPrimitive(stoff).findAttribute("TEXCOORD_0"), nullptr);
}

TEST(OffReader, RepeatedIndicesAreKept) {
  Result<Scene> scene = readOff(writeOff("repeat", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 1 1 2\n"));
  EXPECT_EQ(onlyPrimitive(scene).indices, (std::vector<uint32_t>{0, 1, 2, 1, 1, 2}));
}

TEST(OffReader, UnsupportedVariantsAreRefusedClearly) {
  Result<Scene> ndim = readOff(test::dataPath("ndim.off"));
  ASSERT_FALSE(ndim.isOk());
  EXPECT_EQ(ndim.status().code(), StatusCode::Unsupported);
  EXPECT_NE(ndim.status().message().find("'nOFF'"), std::string::npos) << ndim.status().message();
  Result<Scene> four = readOff(test::dataPath("homogeneous.off"));
  ASSERT_FALSE(four.isOk());
  EXPECT_EQ(four.status().code(), StatusCode::Unsupported);
  EXPECT_NE(four.status().message().find("'4OFF'"), std::string::npos) << four.status().message();
  Result<Scene> binary = readOff(writeOff("binary", "OFF BINARY\n"));
  ASSERT_FALSE(binary.isOk());
  EXPECT_EQ(binary.status().code(), StatusCode::Unsupported);
}

TEST(OffReader, BadInputFailsWithOneLineNamingTheFile) {
  struct Case {
    const char* name;
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"keyword", "OBJ\n3 1 0\n", "not an OFF file"},
      {"fewer_vertices", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "ends after 0 of 1 faces"},
      {"short_vertex", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "vertex 1 has 2 values"},
      {"fewer_faces", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "ends after 1 of 2 faces"},
      {"short_face", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "lists 2 of its 3 vertices"},
      {"negative", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "face 0 uses vertex -1"},
      {"nan", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {"bad_count", "OFF\nthree 1 0\n", "bad vertex count"},
      {"huge", "OFF\n2147483648 2147483648 0\n0 0 0\n", "too few"},
      {"only_header", "OFF\n", "ends before the vertex count"},
      {"no_faces", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces"},
  };
  for (const Case& c : cases) {
    std::string path = writeOff(c.name, c.text);
    Result<Scene> scene = readOff(path);
    ASSERT_FALSE(scene.isOk()) << c.name;
    const std::string& message = scene.status().message();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(OffReader, OutOfRangeAndTruncatedFilesInTestData) {
  std::string path = test::dataPath("out_of_range.off");
  Result<Scene> range = readOff(path);
  ASSERT_FALSE(range.isOk());
  EXPECT_EQ(range.status().message(), path + ": face 0 uses vertex 3, but only 3 vertices exist");
  Result<Scene> truncated = readOff(test::dataPath("truncated.off"));
  ASSERT_FALSE(truncated.isOk());
  EXPECT_EQ(truncated.status().code(), StatusCode::Truncated);
}

TEST(OffReader, SharedFeline) {
  std::string path = test::sharedModel("feline.off");
  if (path.empty()) GTEST_SKIP() << "shared models not available";
  Result<Scene> scene = readOff(path);
  const Primitive& p = onlyPrimitive(scene);
  // The counts line, read independently of the reader.
  std::ifstream in(path);
  std::string keyword;
  uint64_t vertices = 0, faces = 0;
  in >> keyword >> vertices >> faces;
  EXPECT_EQ(p.vertexCount(), vertices);
  EXPECT_EQ(p.triangleCount(), faces);
}

}  // namespace
}  // namespace pwmesh
