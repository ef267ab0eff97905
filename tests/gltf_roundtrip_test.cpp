// Every glTF in samples/ and the shared models: read, rewrite as one GLB,
// read back, and check that nothing changed but the packing (JSON objects,
// every accessor's decoded values, image bytes, the mesh model), that the
// rewrite is deterministic, and that the Khronos glTF-Validator reports 0
// errors for the output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "node_tools.h"
#include "pwmesh/file_io.h"
#include "pwmesh/gltf_accessor.h"
#include "pwmesh/gltf_passthrough.h"
#include "pwmesh/gltf_source.h"
#include "pwmesh/scene_reader.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// "samples/Fox.glb" or "shared/FlightHelmet/FlightHelmet.gltf".
std::vector<std::string> roundTripInputs() {
  std::set<std::string> names;
  auto collect = [&names](const fs::path& dir, const std::string& prefix, int depth) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return;
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it) {
      if (it.depth() > depth) continue;
      const std::string ext = it->path().extension().string();
      if (ext == ".glb" || ext == ".gltf") names.insert(prefix + fs::relative(it->path(), dir).generic_string());
    }
  };
  collect(fs::path(test::sourceDir()) / "samples", "samples/", 0);
  // The shared models named in the task, plus any other glTF found there.
  for (const char* known : {"BoxTextured.glb", "Duck.glb", "Fox.glb", "SheenCloth.glb",
                            "FlightHelmet/FlightHelmet.gltf", "MorphStressTest/MorphStressTest.gltf"})
    names.insert(std::string("shared/") + known);
  const std::string shared = test::sharedModelsDir();
  if (!shared.empty()) collect(shared, "shared/", 1);
  return {names.begin(), names.end()};
}

std::string inputPath(const std::string& name) {
  if (name.rfind("samples/", 0) == 0) return test::samplePath(name.substr(8));
  return test::sharedModel(name.substr(7));
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string out;
  for (char c : info.param) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

Json withoutKeys(Json object, std::initializer_list<const char*> keys) {
  for (const char* key : keys) object.erase(key);
  return object;
}

std::vector<uint8_t> viewBytes(const GltfSource& source, size_t view) {
  const Json& v = source.document["bufferViews"][view];
  const auto& buffer = source.buffers.at(v["buffer"].get<size_t>());
  const size_t offset = v.value("byteOffset", size_t(0));
  return {buffer.begin() + static_cast<std::ptrdiff_t>(offset),
          buffer.begin() + static_cast<std::ptrdiff_t>(offset + v["byteLength"].get<size_t>())};
}

bool sameValues(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

// The bytes of the file and of every external resource it references.
uint64_t inputBytes(const std::string& path, const GltfSource& source) {
  uint64_t total = fs::file_size(path);
  for (const char* kind : {"buffers", "images"}) {
    if (!source.document.contains(kind)) continue;
    for (const Json& item : source.document[kind]) {
      const std::string uri = item.value("uri", std::string());
      if (uri.empty() || uri.rfind("data:", 0) == 0) continue;
      std::string decoded;  // the sample URIs use at most %20
      for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size()) {
          decoded += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
          i += 2;
        } else {
          decoded += uri[i];
        }
      }
      total += fs::file_size(fs::path(source.directory) / decoded);
    }
  }
  return total;
}

void expectSameDocument(const GltfSource& in, const GltfSource& out) {
  // Everything but the binary containers is copied verbatim.
  EXPECT_EQ(withoutKeys(in.document, {"buffers", "bufferViews", "images"}),
            withoutKeys(out.document, {"buffers", "bufferViews", "images"}));
  ASSERT_EQ(out.document["buffers"].size(), 1u);
  EXPECT_FALSE(out.document["buffers"][0].contains("uri"));

  // Source bufferViews keep their index, properties and bytes; images may add views after them.
  const size_t views = in.document.value("bufferViews", Json::array()).size();
  ASSERT_GE(out.document.value("bufferViews", Json::array()).size(), views);
  for (size_t i = 0; i < views; ++i) {
    EXPECT_EQ(withoutKeys(in.document["bufferViews"][i], {"buffer", "byteOffset"}),
              withoutKeys(out.document["bufferViews"][i], {"buffer", "byteOffset"}))
        << "bufferView " << i;
    EXPECT_TRUE(viewBytes(in, i) == viewBytes(out, i)) << "bufferView " << i;
  }

  ASSERT_EQ(in.images.size(), out.images.size());
  for (size_t i = 0; i < in.images.size(); ++i) {
    const Json& before = in.document["images"][i];
    const Json& after = out.document["images"][i];
    EXPECT_EQ(withoutKeys(before, {"uri", "bufferView", "mimeType"}), withoutKeys(after, {"uri", "bufferView", "mimeType"}));
    EXPECT_FALSE(after.contains("uri")) << "image " << i;
    EXPECT_TRUE(after.contains("bufferView")) << "image " << i;
    if (before.contains("mimeType")) {
      EXPECT_EQ(before["mimeType"], after["mimeType"]) << "image " << i;
    }
    EXPECT_EQ(in.images[i].mimeType, out.images[i].mimeType) << "image " << i;
    EXPECT_TRUE(in.images[i].bytes == out.images[i].bytes) << "image " << i;
  }

  const size_t accessors = in.document.value("accessors", Json::array()).size();
  ASSERT_EQ(out.document.value("accessors", Json::array()).size(), accessors);
  for (size_t i = 0; i < accessors; ++i) {
    Result<AccessorValues> a = decodeAccessor(in, i);
    Result<AccessorValues> b = decodeAccessor(out, i);
    ASSERT_TRUE(a.isOk()) << a.status().message();
    ASSERT_TRUE(b.isOk()) << b.status().message();
    EXPECT_TRUE(sameValues(a->values, b->values)) << "accessor " << i;
  }
}

void expectSameScene(const Scene& in, const Scene& out) {
  ASSERT_EQ(in.primitives.size(), out.primitives.size());
  for (size_t i = 0; i < in.primitives.size(); ++i) {
    const Primitive& a = in.primitives[i];
    const Primitive& b = out.primitives[i];
    EXPECT_EQ(a.mesh, b.mesh);
    EXPECT_EQ(a.primitive, b.primitive);
    EXPECT_TRUE(a.positions == b.positions) << "primitive " << i;
    EXPECT_TRUE(a.indices == b.indices) << "primitive " << i;
    ASSERT_EQ(a.attributes.size(), b.attributes.size());
    for (size_t k = 0; k < a.attributes.size(); ++k) {
      EXPECT_EQ(a.attributes[k].name, b.attributes[k].name);
      EXPECT_TRUE(a.attributes[k].values == b.attributes[k].values) << a.attributes[k].name;
    }
  }
  ASSERT_EQ(in.gltf->passedThrough.size(), out.gltf->passedThrough.size());
  for (size_t i = 0; i < in.gltf->passedThrough.size(); ++i)
    EXPECT_EQ(in.gltf->passedThrough[i].reason, out.gltf->passedThrough[i].reason);
}

class GltfRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(GltfRoundTrip, RewriteAsGlbLosesNothingAndValidates) {
  const std::string path = inputPath(GetParam());
  if (path.empty()) GTEST_SKIP() << GetParam() << " is not present";
  ASSERT_TRUE(test::nodeToolsInstalled());

  Result<Scene> in = readGltf(path);
  ASSERT_TRUE(in.isOk()) << in.status().message();
  Result<std::vector<uint8_t>> glb = rewriteAsGlb(*in->gltf);
  ASSERT_TRUE(glb.isOk()) << glb.status().message();
  std::string outName = GetParam();
  std::replace(outName.begin(), outName.end(), '/', '_');
  const std::string outPath = test::tempPath("roundtrip_" + fs::path(outName).stem().string() + ".glb");
  ASSERT_TRUE(writeFileBytes(outPath, *glb).isOk());

  Result<Scene> out = readGltf(outPath);
  ASSERT_TRUE(out.isOk()) << out.status().message();
  expectSameDocument(*in->gltf, *out->gltf);
  expectSameScene(*in, *out);

  // Deterministic, and a fixed point: rewriting the output gives the same bytes.
  Result<std::vector<uint8_t>> again = rewriteAsGlb(*in->gltf);
  ASSERT_TRUE(again.isOk());
  EXPECT_TRUE(*glb == *again);
  Result<std::vector<uint8_t>> twice = rewriteAsGlb(*out->gltf);
  ASSERT_TRUE(twice.isOk());
  EXPECT_TRUE(*glb == *twice);

  const test::CommandResult validation = test::validateGltf(outPath);
  EXPECT_EQ(validation.exitCode, 0) << validation.output;
  std::cout << GetParam() << ": " << inputBytes(path, *in->gltf) << " bytes in, " << glb->size()
            << " bytes out; " << in->primitives.size() << " primitives, " << in->gltf->passedThrough.size()
            << " passed through\n  " << validation.output.substr(0, validation.output.find('\n')) << "\n";
  for (const auto& warning : in->warnings) std::cout << "  reader warning: " << warning << "\n";
}

INSTANTIATE_TEST_SUITE_P(Inputs, GltfRoundTrip, ::testing::ValuesIn(roundTripInputs()), testName);

}  // namespace
}  // namespace pwmesh
