#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>
#include <string>

#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

std::string writeObj(const std::string& name, const std::string& text) {
  std::string path = test::tempPath("obj_reader_" + name + ".obj");
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const Primitive& onlyPrimitive(const Result<Scene>& scene) {
  EXPECT_TRUE(scene.isOk()) << scene.status().message();
  EXPECT_EQ(scene->primitives.size(), 1u);
  return scene->primitives.at(0);
}

bool hasWarningContaining(const Scene& scene, const std::string& text) {
  for (const std::string& w : scene.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(ObjReader, PositionsOnlyKeepTheVLinesInOrder) {
  // Vertex 5 is used by no face and must still be there, in place.
  std::string path = writeObj("positions", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 9 9 9\nf 1 2 3 4\n");
  Result<Scene> scene = readObj(path);
  const Primitive& p = onlyPrimitive(scene);
  EXPECT_EQ(scene->format, "obj");
  ASSERT_EQ(p.vertexCount(), 5u);
  EXPECT_EQ(p.positions[12], 9.0f);
  EXPECT_EQ(p.positions[3], 1.0f);
  EXPECT_TRUE(p.attributes.empty());
  // The quad is fanned from its first corner.
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(ObjReader, UvsAndNormalsBuildOneVertexPerTriple) {
  Result<Scene> scene = readObj(test::dataPath("quad_uv_normal.obj"));
  const Primitive& p = onlyPrimitive(scene);
  // Triples: 1/1/1 2/2/1 3/3/1 4/4/1 2/5/1 5/5/1 3/5/1 -> 7 vertices.
  ASSERT_EQ(p.vertexCount(), 7u);
  ASSERT_EQ(p.triangleCount(), 3u);
  const VertexAttribute* uv = p.findAttribute("TEXCOORD_0");
  const VertexAttribute* normal = p.findAttribute("NORMAL");
  ASSERT_NE(uv, nullptr);
  ASSERT_NE(normal, nullptr);
  EXPECT_EQ(uv->components, 2);
  EXPECT_EQ(normal->components, 3);
  // glTF's v axis points down: vt 0 1 becomes (0, 0), vt 0.25 0.75 becomes (0.25, 0.25).
  EXPECT_FLOAT_EQ(uv->values[3 * 2 + 0], 0.0f);
  EXPECT_FLOAT_EQ(uv->values[3 * 2 + 1], 0.0f);
  EXPECT_FLOAT_EQ(uv->values[0 * 2 + 1], 1.0f);
  EXPECT_FLOAT_EQ(uv->values[4 * 2 + 1], 0.25f);
  EXPECT_FLOAT_EQ(normal->values[6 * 3 + 2], 1.0f);
  // Vertex 4 (second face, first corner) sits at position 2 = (1, 0, 0).
  EXPECT_EQ(p.positions[4 * 3 + 0], 1.0f);
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 4, 5, 6}));
  // One warning per ignored kind.
  EXPECT_TRUE(hasWarningContaining(*scene, "'mtllib'"));
  EXPECT_TRUE(hasWarningContaining(*scene, "'usemtl'"));
  EXPECT_TRUE(hasWarningContaining(*scene, "'s'"));
}

TEST(ObjReader, AllIndexFormsAndNegativeIndicesAgree) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n";
  Result<Scene> absolute = readObj(writeObj("absolute", head + "f 1/1/1 2/2/1 3/3/1\n"));
  Result<Scene> relative = readObj(writeObj("relative", head + "f -3/-3/-1 -2/-2/-1 -1/-1/-1\n"));
  const Primitive& a = onlyPrimitive(absolute);
  const Primitive& r = onlyPrimitive(relative);
  EXPECT_EQ(a.positions, r.positions);
  EXPECT_EQ(a.indices, r.indices);
  EXPECT_EQ(a.findAttribute("TEXCOORD_0")->values, r.findAttribute("TEXCOORD_0")->values);

  Result<Scene> vOnly = readObj(writeObj("v", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  Result<Scene> vvt = readObj(writeObj("vvt", head + "f 1/1 2/2 3/3\n"));
  Result<Scene> vvn = readObj(writeObj("vvn", head + "f 1//1 2//1 3//1\n"));
  EXPECT_TRUE(onlyPrimitive(vOnly).attributes.empty());
  EXPECT_NE(onlyPrimitive(vvt).findAttribute("TEXCOORD_0"), nullptr);
  EXPECT_EQ(onlyPrimitive(vvt).findAttribute("NORMAL"), nullptr);
  EXPECT_NE(onlyPrimitive(vvn).findAttribute("NORMAL"), nullptr);
  EXPECT_EQ(onlyPrimitive(vvn).findAttribute("TEXCOORD_0"), nullptr);
  for (const Result<Scene>* s : {&vOnly, &vvt, &vvn}) EXPECT_EQ(onlyPrimitive(*s).triangleCount(), 1u);
}

TEST(ObjReader, RelativeIndicesCountOnlyWhatCameBefore) {
  // -1 in the first face is vertex 3; in the second it is vertex 4.
  Result<Scene> scene = readObj(writeObj("relative_order", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -1\nv 1 1 0\nf 2 -1 3\n"));
  EXPECT_EQ(onlyPrimitive(scene).indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
}

TEST(ObjReader, FacesFromEveryGroupAndObjectAreKept) {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
  text += "o first\ng a\nf 1 2 3\ng b\nf 2 4 3\no second\ng c\nf 1 2 4\n";
  Result<Scene> scene = readObj(writeObj("groups", text));
  EXPECT_EQ(onlyPrimitive(scene).triangleCount(), 3u);
  EXPECT_TRUE(hasWarningContaining(*scene, "3 groups"));
  EXPECT_TRUE(hasWarningContaining(*scene, "2 objects"));
}

TEST(ObjReader, LinesAndPointsAreDroppedWithAWarning) {
  Result<Scene> scene = readObj(writeObj("lines", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\np 1\nf 1 2 3\n"));
  EXPECT_EQ(onlyPrimitive(scene).triangleCount(), 1u);
  EXPECT_TRUE(hasWarningContaining(*scene, "2 'l' lines"));
  EXPECT_TRUE(hasWarningContaining(*scene, "1 'p' line"));
}

TEST(ObjReader, VertexColoursBecomeColor0) {
  Result<Scene> scene = readObj(writeObj("colours", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n"));
  const Primitive& p = onlyPrimitive(scene);
  const VertexAttribute* color = p.findAttribute("COLOR_0");
  ASSERT_NE(color, nullptr);
  EXPECT_EQ(color->components, 3);
  EXPECT_EQ(color->values, (std::vector<float>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(p.positions[3], 1.0f);
}

TEST(ObjReader, CrlfCommentsAndRepeatedIndicesAreKept) {
  Result<Scene> scene =
      readObj(writeObj("crlf", "# header\r\nv 0 0 0 # origin\r\nv 1 0 0\r\nv 0 1 0\r\n\r\nf 1 2 3\r\nf 1 1 2\r\n"));
  const Primitive& p = onlyPrimitive(scene);
  EXPECT_EQ(p.vertexCount(), 3u);
  // The degenerate face stays; the codec decides what to do with it.
  EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 0, 0, 1}));
}

TEST(ObjReader, FacesMayUseVerticesDefinedLater) {
  Result<Scene> scene = readObj(writeObj("forward", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"));
  EXPECT_EQ(onlyPrimitive(scene).triangleCount(), 1u);
}

struct BadObj {
  const char* name;
  const char* text;
  const char* expected;  // part of the message
};

TEST(ObjReader, BadInputFailsWithOneLineNamingTheFile) {
  const BadObj cases[] = {
      {"index_zero", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "start at 1"},
      {"before_first", "v 0 0 0\nf -1 -2 -3\n", "vertex -2"},
      {"bad_number", "v 0 0 zero\n", "'zero'"},
      {"too_few", "v 0 0\n", "found 2 values"},
      {"inf", "v 0 0 1e999\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
      {"bad_corner", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n", "'1/x'"},
      {"no_faces", "v 0 0 0\nv 1 0 0\n", "no faces"},
      {"no_vertices", "# nothing\n", "no vertices"},
      {"uv_range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", "texture coordinate 2, but only 1 exist"},
  };
  for (const BadObj& c : cases) {
    std::string path = writeObj(c.name, c.text);
    Result<Scene> scene = readObj(path);
    ASSERT_FALSE(scene.isOk()) << c.name;
    const std::string& message = scene.status().message();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(ObjReader, OutOfRangeIndexNamesTheLineAndCounts) {
  Result<Scene> scene = readObj(test::dataPath("out_of_range.obj"));
  ASSERT_FALSE(scene.isOk());
  EXPECT_NE(scene.status().message().find("line 4: face uses vertex 4, but only 3 vertices exist"), std::string::npos)
      << scene.status().message();
  Result<Scene> nan = readObj(test::dataPath("nan_vertex.obj"));
  ASSERT_FALSE(nan.isOk());
  EXPECT_NE(nan.status().message().find("line 3"), std::string::npos) << nan.status().message();
}

TEST(ObjReader, EmptyMissingAndBinaryFilesFail) {
  Result<Scene> empty = readObj(test::dataPath("empty.obj"));
  ASSERT_FALSE(empty.isOk());
  EXPECT_NE(empty.status().message().find("empty"), std::string::npos);
  Result<Scene> missing = readObj(test::dataPath("no_such_file.obj"));
  ASSERT_FALSE(missing.isOk());
  EXPECT_EQ(missing.status().code(), StatusCode::IoError);
  Result<Scene> garbage = readObj(test::dataPath("garbage.obj"));
  ASSERT_FALSE(garbage.isOk());
  EXPECT_NE(garbage.status().message().find("garbage.obj: "), std::string::npos);
}

TEST(ObjReader, SharedModelWithUvsUsesExactlyItsVLinePositions) {
  std::string path = test::sharedModel("spot.obj");
  if (path.empty()) GTEST_SKIP() << "shared models not available";
  Result<Scene> scene = readObj(path);
  const Primitive& p = onlyPrimitive(scene);
  ASSERT_NE(p.findAttribute("TEXCOORD_0"), nullptr);
  using Position = std::array<float, 3>;
  std::vector<Position> fromReader, fromFile;
  for (uint32_t i = 0; i < p.vertexCount(); ++i) fromReader.push_back({p.positions[3 * i], p.positions[3 * i + 1], p.positions[3 * i + 2]});
  // An independent, slow parse of the v lines.
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream fields(line.substr(2));
    Position pos;
    fields >> pos[0] >> pos[1] >> pos[2];
    fromFile.push_back(pos);
  }
  auto distinct = [](std::vector<Position> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  // UV seams split positions into several vertices, but no position is lost or invented.
  EXPECT_GT(fromReader.size(), fromFile.size());
  EXPECT_EQ(distinct(fromReader), distinct(fromFile));
}

}  // namespace
}  // namespace pwmesh
