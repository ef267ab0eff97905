// The byte offsets at which loader/js/pwmesh_loader.mjs reads the C API's
// structs. They are checked here, when the WebAssembly module is built, so
// that a change to pwmesh_c.h cannot silently break the JavaScript wrapper.
#include <cstddef>

#include "pwmesh/pwmesh_c.h"

static_assert(sizeof(void*) == 4, "the JavaScript wrapper reads a wasm32 build");

static_assert(sizeof(pwmesh_options) == 24);
static_assert(offsetof(pwmesh_options, max_vertices) == 0 && offsetof(pwmesh_options, max_triangles) == 4 &&
              offsetof(pwmesh_options, output_format) == 8);

static_assert(sizeof(pwmesh_quantized) == 56);
static_assert(offsetof(pwmesh_quantized, data) == 0 && offsetof(pwmesh_quantized, component_type) == 4 &&
              offsetof(pwmesh_quantized, components) == 8 && offsetof(pwmesh_quantized, stride) == 12 &&
              offsetof(pwmesh_quantized, encoding) == 16 && offsetof(pwmesh_quantized, bits) == 20 &&
              offsetof(pwmesh_quantized, offset) == 24 && offsetof(pwmesh_quantized, scale) == 40);

static_assert(sizeof(pwmesh_primitive_info) == 20);
static_assert(offsetof(pwmesh_primitive_info, mesh) == 0 && offsetof(pwmesh_primitive_info, primitive) == 4 &&
              offsetof(pwmesh_primitive_info, version) == 8 && offsetof(pwmesh_primitive_info, supported) == 12 &&
              offsetof(pwmesh_primitive_info, level_count) == 16);

static_assert(sizeof(pwmesh_level_info) == 40);
static_assert(offsetof(pwmesh_level_info, vertex_count) == 0 && offsetof(pwmesh_level_info, triangle_count) == 4 &&
              offsetof(pwmesh_level_info, error) == 8 && offsetof(pwmesh_level_info, buffer_view) == 12 &&
              offsetof(pwmesh_level_info, uri) == 16 && offsetof(pwmesh_level_info, byte_offset) == 24 &&
              offsetof(pwmesh_level_info, byte_length) == 32);

static_assert(sizeof(pwmesh_mesh_view) == 76);
static_assert(offsetof(pwmesh_mesh_view, vertex_count) == 0 && offsetof(pwmesh_mesh_view, triangle_count) == 4 &&
              offsetof(pwmesh_mesh_view, positions) == 8 && offsetof(pwmesh_mesh_view, quantized_positions) == 12 &&
              offsetof(pwmesh_mesh_view, indices) == 68 &&
              offsetof(pwmesh_mesh_view, attribute_count) == 72);

static_assert(sizeof(pwmesh_attribute_view) == 80);
static_assert(offsetof(pwmesh_attribute_view, name) == 0 && offsetof(pwmesh_attribute_view, components) == 4 &&
              offsetof(pwmesh_attribute_view, data) == 8 && offsetof(pwmesh_attribute_view, component_type) == 12 &&
              offsetof(pwmesh_attribute_view, normalized) == 16 && offsetof(pwmesh_attribute_view, accessor) == 20 &&
              offsetof(pwmesh_attribute_view, quantized) == 24);

static_assert(sizeof(pwmesh_mesh_delta) == 48);
static_assert(offsetof(pwmesh_mesh_delta, first_level) == 0 && offsetof(pwmesh_mesh_delta, levels_decoded) == 4 &&
              offsetof(pwmesh_mesh_delta, appended_vertices_first) == 8 && offsetof(pwmesh_mesh_delta, appended_vertices_count) == 12 &&
              offsetof(pwmesh_mesh_delta, changed_vertices_first) == 16 && offsetof(pwmesh_mesh_delta, changed_vertices_count) == 20 &&
              offsetof(pwmesh_mesh_delta, rewritten_triangles) == 24 && offsetof(pwmesh_mesh_delta, rewritten_triangle_count) == 28 &&
              offsetof(pwmesh_mesh_delta, appended_triangles_first) == 32 && offsetof(pwmesh_mesh_delta, appended_triangles_count) == 36 &&
              offsetof(pwmesh_mesh_delta, changed_vertex_list) == 40 && offsetof(pwmesh_mesh_delta, changed_vertex_count) == 44);
