// The C API: the same flows as the C++ API through opaque handles, with error
// codes and messages on the handles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "loader_test_assets.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/loader.h"
#include "pwmesh/pwmesh_c.h"
#include "test_paths.h"

namespace pwmesh {
namespace {

TEST(LoaderCApi, OpensAFileListsLevelsAndDecodesEveryLevel) {
  const EncodedStream s = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12));
  ASSERT_FALSE(s.bytes.empty());
  const std::string dir = test::tempPath("loader_c_api");
  std::filesystem::create_directories(dir);
  const std::string path = test::writeTestAsset(test::makeTestAsset({{0, &s}}), test::AssetLayout::Glb, dir, "torus");
  ASSERT_FALSE(path.empty());

  pwmesh_asset* asset = nullptr;
  ASSERT_EQ(pwmesh_asset_open_file(path.c_str(), nullptr, &asset), PWMESH_OK) << pwmesh_asset_error(asset);
  EXPECT_STREQ(pwmesh_asset_error(asset), "");
  ASSERT_EQ(pwmesh_asset_primitive_count(asset), 1u);
  pwmesh_primitive_info info;
  ASSERT_EQ(pwmesh_asset_primitive_info(asset, 0, &info), PWMESH_OK);
  EXPECT_EQ(info.level_count, s.levels.size());
  EXPECT_EQ(info.supported, 1);
  EXPECT_EQ(pwmesh_asset_primitive_info(asset, 1, &info), PWMESH_INVALID_ARGUMENT);
  pwmesh_level_info level;
  ASSERT_EQ(pwmesh_asset_level_info(asset, 0, 1, &level), PWMESH_OK);
  EXPECT_EQ(level.byte_length, s.levels[1].bytes);
  EXPECT_STREQ(level.uri, "");

  pwmesh_mesh* mesh = nullptr;
  ASSERT_EQ(pwmesh_asset_create_mesh(asset, 5, &mesh), PWMESH_INVALID_ARGUMENT);
  ASSERT_NE(mesh, nullptr);
  EXPECT_NE(std::string(pwmesh_mesh_error(mesh)).find("primitive 5"), std::string::npos) << pwmesh_mesh_error(mesh);
  EXPECT_STREQ(pwmesh_asset_error(asset), "") << "a failed create_mesh leaves the shared asset untouched";
  pwmesh_mesh_destroy(mesh);
  ASSERT_EQ(pwmesh_asset_create_mesh(asset, 0, &mesh), PWMESH_OK);
  pwmesh_asset_destroy(asset);  // the mesh keeps what it needs
  const uint32_t last = pwmesh_mesh_level_count(mesh) - 1;
  ASSERT_EQ(pwmesh_mesh_decode_to(mesh, 1), PWMESH_OK) << pwmesh_mesh_error(mesh);
  ASSERT_EQ(pwmesh_mesh_decode_to(mesh, last), PWMESH_OK) << pwmesh_mesh_error(mesh);
  EXPECT_EQ(pwmesh_mesh_decoded_levels(mesh), last + 1);
  EXPECT_EQ(pwmesh_mesh_level_for_error(mesh, 0.0f), last);

  codec::StreamDecoder reference;
  ASSERT_TRUE(reference.decodeStream(s.bytes.data(), s.bytes.size()).isOk());
  pwmesh_mesh_view view;
  pwmesh_mesh_get_view(mesh, &view);
  EXPECT_EQ(view.vertex_count, reference.mesh().wedgeCount());
  EXPECT_EQ(view.triangle_count, reference.mesh().triangleCount());
  EXPECT_EQ(std::memcmp(view.indices, reference.mesh().cornerWedges.data(), 12 * size_t(view.triangle_count)), 0);
  ASSERT_EQ(view.attribute_count, 6u);
  const int normal = pwmesh_mesh_find_attribute(mesh, "NORMAL");
  ASSERT_GE(normal, 0);
  EXPECT_EQ(pwmesh_mesh_find_attribute(mesh, "COLOR_7"), -1);
  pwmesh_attribute_view attribute;
  ASSERT_EQ(pwmesh_mesh_get_attribute(mesh, uint32_t(normal), &attribute), PWMESH_OK);
  EXPECT_STREQ(attribute.name, "NORMAL");
  EXPECT_EQ(attribute.components, 3u);
  const std::vector<float> normals = reference.attributeAsFloat(size_t(normal));
  EXPECT_EQ(std::memcmp(attribute.data, normals.data(), normals.size() * 4), 0);
  EXPECT_EQ(pwmesh_mesh_get_attribute(mesh, 6, &attribute), PWMESH_INVALID_ARGUMENT);

  pwmesh_mesh_delta delta;
  pwmesh_mesh_get_delta(mesh, &delta);
  EXPECT_EQ(delta.first_level, 2u);
  EXPECT_EQ(delta.appended_vertices_first + delta.appended_vertices_count, view.vertex_count);
  EXPECT_EQ(delta.changed_vertices_count, 0u);
  EXPECT_GT(delta.rewritten_triangle_count, 0u);

  // Errors carry a code and a message on the handle.
  EXPECT_EQ(pwmesh_mesh_decode_next(mesh, nullptr, 0), PWMESH_INVALID_ARGUMENT);
  EXPECT_STRNE(pwmesh_mesh_error(mesh), "");
  pwmesh_mesh_destroy(mesh);
}

struct Source {
  std::vector<std::vector<uint8_t>> views;
  static int get(void* user, uint32_t view, const uint8_t** data, size_t* size) {
    auto* self = static_cast<Source*>(user);
    if (view >= self->views.size() || self->views[view].empty()) return 0;
    *data = self->views[view].data();
    *size = self->views[view].size();
    return 1;
  }
};

TEST(LoaderCApi, ExtensionObjectWithCallbackAndQuantizedPositions) {
  const EncodedStream s = test::encodeTestMesh(test::makeSphere(10, 14));
  const test::TestAsset a = test::makeTestAsset({{0, &s}});
  Source source;
  for (const auto& v : a.json["bufferViews"]) {
    const size_t offset = v["byteOffset"].get<size_t>(), length = v["byteLength"].get<size_t>();
    source.views.emplace_back(a.bin.begin() + ptrdiff_t(offset), a.bin.begin() + ptrdiff_t(offset + length));
  }
  source.views.back().clear();  // the last level has not arrived
  const std::string ext = a.json["meshes"][0]["primitives"][0]["extensions"][kExtensionName].dump();
  pwmesh_options options;
  pwmesh_options_init(&options);
  options.output_format = PWMESH_OUTPUT_QUANTIZED;
  pwmesh_mesh* mesh = nullptr;
  ASSERT_EQ(pwmesh_mesh_open_extension(ext.data(), ext.size(), &Source::get, &source, &options, &mesh), PWMESH_OK);
  const uint32_t last = pwmesh_mesh_level_count(mesh) - 1;
  EXPECT_EQ(pwmesh_mesh_decode_to(mesh, last), PWMESH_TRUNCATED);
  EXPECT_NE(std::string(pwmesh_mesh_error(mesh)).find("level " + std::to_string(last)), std::string::npos) << pwmesh_mesh_error(mesh);
  EXPECT_EQ(pwmesh_mesh_decoded_levels(mesh), last);
  pwmesh_mesh_view view;
  pwmesh_mesh_get_view(mesh, &view);
  EXPECT_EQ(view.positions, nullptr);
  ASSERT_NE(view.quantized_positions.data, nullptr);
  EXPECT_EQ(view.quantized_positions.bits, 12);
  EXPECT_EQ(view.quantized_positions.component_type, 5123);
  EXPECT_EQ(view.quantized_positions.components, 3u);
  EXPECT_EQ(view.quantized_positions.stride, 4u);
  EXPECT_EQ(view.quantized_positions.encoding, PWMESH_ENCODING_LINEAR);
  EXPECT_GT(view.quantized_positions.scale[0], 0.0f);
  const auto* q = static_cast<const uint16_t*>(view.quantized_positions.data);
  for (uint32_t v = 0; v < view.vertex_count; ++v) {
    EXPECT_LE(q[4 * v], 4095);
    EXPECT_EQ(q[4 * v + 3], 0);
  }
  // The last level's bytes arrive: decode_next takes them.
  const auto& lastView = a.json["bufferViews"].back();
  const uint8_t* bytes = a.bin.data() + lastView["byteOffset"].get<size_t>();
  EXPECT_EQ(pwmesh_mesh_decode_next(mesh, bytes, lastView["byteLength"].get<size_t>()), PWMESH_OK) << pwmesh_mesh_error(mesh);
  EXPECT_STREQ(pwmesh_mesh_error(mesh), "");
  pwmesh_mesh_destroy(mesh);
}

// PWMESH_OUTPUT_QUANTIZED through the C API: positions and a Linear attribute
// dequantize to what PWMESH_OUTPUT_FLOAT32 gives, normals come as octahedral integers.
TEST(LoaderCApi, QuantizedOutputDequantizesToTheFloatOutput) {
  const EncodedStream s = test::encodeAttributedMesh(test::makeAttributedTorus(24, 12));
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s}}).glb();
  pwmesh_options options;
  pwmesh_options_init(&options);
  EXPECT_EQ(options.output_format, PWMESH_OUTPUT_FLOAT32);
  pwmesh_mesh* meshes[2] = {nullptr, nullptr};
  for (int quantized = 0; quantized < 2; ++quantized) {
    options.output_format = quantized ? PWMESH_OUTPUT_QUANTIZED : PWMESH_OUTPUT_FLOAT32;
    pwmesh_asset* asset = nullptr;
    ASSERT_EQ(pwmesh_asset_open_bytes(glb.data(), glb.size(), &options, &asset), PWMESH_OK) << pwmesh_asset_error(asset);
    ASSERT_EQ(pwmesh_asset_create_mesh(asset, 0, &meshes[quantized]), PWMESH_OK);
    pwmesh_asset_destroy(asset);
    ASSERT_EQ(pwmesh_mesh_decode_to(meshes[quantized], 2), PWMESH_OK) << pwmesh_mesh_error(meshes[quantized]);
  }
  pwmesh_mesh_view fv, qv;
  pwmesh_mesh_get_view(meshes[0], &fv);
  pwmesh_mesh_get_view(meshes[1], &qv);
  ASSERT_EQ(qv.vertex_count, fv.vertex_count);
  EXPECT_EQ(fv.quantized_positions.data, nullptr);
  EXPECT_EQ(qv.positions, nullptr);
  ASSERT_NE(qv.quantized_positions.data, nullptr);
  const auto* qp = static_cast<const uint16_t*>(qv.quantized_positions.data);
  for (uint32_t v = 0; v < qv.vertex_count; ++v)
    for (int k = 0; k < 3; ++k)
      ASSERT_FLOAT_EQ(float(qp[4 * v + k]) * qv.quantized_positions.scale[k] + qv.quantized_positions.offset[k], fv.positions[3 * v + k]);

  pwmesh_attribute_view fa, qa;
  const int uv = pwmesh_mesh_find_attribute(meshes[1], "TEXCOORD_0");
  ASSERT_GE(uv, 0);
  ASSERT_EQ(pwmesh_mesh_get_attribute(meshes[0], uint32_t(uv), &fa), PWMESH_OK);
  ASSERT_EQ(pwmesh_mesh_get_attribute(meshes[1], uint32_t(uv), &qa), PWMESH_OK);
  EXPECT_EQ(qa.data, nullptr);
  ASSERT_NE(qa.quantized.data, nullptr);
  EXPECT_EQ(qa.quantized.encoding, PWMESH_ENCODING_LINEAR);
  EXPECT_EQ(qa.quantized.component_type, 5123) << "12-bit texture coordinates";
  ASSERT_EQ(qa.quantized.stride, 2u);
  const auto* quv = static_cast<const uint16_t*>(qa.quantized.data);
  for (uint32_t v = 0; v < qv.vertex_count; ++v)
    for (int c = 0; c < 2; ++c) {
      ASSERT_LE(quv[2 * v + c], 4095);
      ASSERT_FLOAT_EQ(float(quv[2 * v + c]) * qa.quantized.scale[c] + qa.quantized.offset[c], fa.data[2 * v + c]);
    }

  const int normal = pwmesh_mesh_find_attribute(meshes[1], "NORMAL");
  ASSERT_GE(normal, 0);
  ASSERT_EQ(pwmesh_mesh_get_attribute(meshes[1], uint32_t(normal), &qa), PWMESH_OK);
  EXPECT_EQ(qa.quantized.encoding, PWMESH_ENCODING_OCTAHEDRAL);
  EXPECT_EQ(qa.quantized.components, 2u);
  EXPECT_EQ(qa.quantized.bits, 10);

  // The delta is the same in both formats.
  pwmesh_mesh_delta fd, qd;
  pwmesh_mesh_get_delta(meshes[0], &fd);
  pwmesh_mesh_get_delta(meshes[1], &qd);
  EXPECT_EQ(0, std::memcmp(&fd.appended_vertices_first, &qd.appended_vertices_first, 4 * sizeof(uint32_t)));
  EXPECT_EQ(fd.rewritten_triangle_count, qd.rewritten_triangle_count);
  for (pwmesh_mesh* m : meshes) pwmesh_mesh_destroy(m);
}

// A lifted stream's deltas list the moved vertices, as the C++ API does.
TEST(LoaderCApi, LiftedDeltaListsTheMovedVertices) {
  const EncodedStream s = test::encodeTestMesh(test::makeTorus(24, 12), 12, true);
  ASSERT_TRUE(s.lifted);
  const std::vector<uint8_t> glb = test::makeTestAsset({{0, &s}}).glb();
  pwmesh_asset* asset = nullptr;
  ASSERT_EQ(pwmesh_asset_open_bytes(glb.data(), glb.size(), nullptr, &asset), PWMESH_OK) << pwmesh_asset_error(asset);
  pwmesh_mesh* mesh = nullptr;
  ASSERT_EQ(pwmesh_asset_create_mesh(asset, 0, &mesh), PWMESH_OK);
  Result<ProgressiveAsset> cpp = ProgressiveAsset::fromBytes(glb.data(), glb.size());
  ASSERT_TRUE(cpp.isOk());
  Result<ProgressiveMesh> reference = cpp->createMesh(0);
  ASSERT_TRUE(reference.isOk());
  uint32_t moved = 0;
  for (uint32_t k = 0; k < pwmesh_mesh_level_count(mesh); ++k) {
    ASSERT_EQ(pwmesh_mesh_decode_to(mesh, k), PWMESH_OK) << pwmesh_mesh_error(mesh);
    ASSERT_TRUE(reference->decodeTo(k).isOk());
    pwmesh_mesh_delta delta;
    pwmesh_mesh_get_delta(mesh, &delta);
    const MeshDelta d = reference->delta();
    ASSERT_EQ(delta.changed_vertex_count, d.changedVertexCount);
    EXPECT_TRUE(std::equal(d.changedVertexList, d.changedVertexList + d.changedVertexCount, delta.changed_vertex_list));
    EXPECT_EQ(delta.changed_vertices_first, d.changedVertices.first);
    EXPECT_EQ(delta.changed_vertices_count, d.changedVertices.count);
    moved += delta.changed_vertex_count;
  }
  EXPECT_GT(moved, 0u);
  pwmesh_mesh_destroy(mesh);
  pwmesh_asset_destroy(asset);
}

TEST(LoaderCApi, FailuresLeaveAHandleWithTheMessage) {
  pwmesh_asset* asset = nullptr;
  EXPECT_EQ(pwmesh_asset_open_file("/nonexistent/model.glb", nullptr, &asset), PWMESH_IO_ERROR);
  ASSERT_NE(asset, nullptr);
  EXPECT_NE(std::string(pwmesh_asset_error(asset)).find("/nonexistent/model.glb"), std::string::npos);
  EXPECT_EQ(pwmesh_asset_primitive_count(asset), 0u);
  pwmesh_mesh* mesh = nullptr;
  EXPECT_EQ(pwmesh_asset_create_mesh(asset, 0, &mesh), PWMESH_INVALID_ARGUMENT);
  pwmesh_asset_destroy(asset);

  const char junk[] = "not json";
  EXPECT_EQ(pwmesh_asset_open_bytes(reinterpret_cast<const uint8_t*>(junk), sizeof junk - 1, nullptr, &asset), PWMESH_PARSE_ERROR);
  EXPECT_STRNE(pwmesh_asset_error(asset), "");
  pwmesh_asset_destroy(asset);

  EXPECT_EQ(pwmesh_mesh_open_extension("{\"version\":99}", 14, nullptr, nullptr, nullptr, &mesh), PWMESH_UNSUPPORTED_VERSION);
  ASSERT_NE(mesh, nullptr);
  EXPECT_NE(std::string(pwmesh_mesh_error(mesh)).find("version 99"), std::string::npos);
  EXPECT_EQ(pwmesh_mesh_level_count(mesh), 0u);
  EXPECT_EQ(pwmesh_mesh_decode_to(mesh, 0), PWMESH_INVALID_ARGUMENT);
  pwmesh_mesh_destroy(mesh);

  EXPECT_STREQ(pwmesh_status_name(PWMESH_TRUNCATED), "truncated");
  uint64_t prefix = 0;
  EXPECT_EQ(pwmesh_glb_prefix_size(reinterpret_cast<const uint8_t*>(junk), sizeof junk, &prefix), PWMESH_TRUNCATED);
  const char notGlb[] = "this is not a binary glTF file";
  EXPECT_EQ(pwmesh_glb_prefix_size(reinterpret_cast<const uint8_t*>(notGlb), sizeof notGlb, &prefix), PWMESH_PARSE_ERROR);
}

}  // namespace
}  // namespace pwmesh
