/* pwmesh loader, C API: the same loader as pwmesh/loader.h behind opaque
 * handles, for language bindings and WebAssembly.
 *
 * Every fallible function returns a pwmesh_status (PWMESH_OK is 0). The text of
 * the last error is kept on the handle it concerns: pwmesh_asset_error() and
 * pwmesh_mesh_error(). The open functions create a handle even when they fail
 * (as sqlite3_open does), so that the message can be read; destroy it anyway.
 * Only when out of memory do they leave *out NULL.
 *
 * Threads: an asset, once opened, may be used by several threads at once
 * (nothing writes to it after opening). A mesh is used by one thread at a
 * time; different meshes decode concurrently. Nothing is global.
 */
#ifndef PWMESH_C_H
#define PWMESH_C_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The same codes as pwmesh::StatusCode. */
typedef enum pwmesh_status {
  PWMESH_OK = 0,
  PWMESH_INVALID_ARGUMENT = 1,
  PWMESH_IO_ERROR = 2,
  PWMESH_PARSE_ERROR = 3,
  PWMESH_UNSUPPORTED = 4,
  PWMESH_TRUNCATED = 5,
  PWMESH_CORRUPT = 6,
  PWMESH_UNSUPPORTED_VERSION = 7,
  PWMESH_LIMIT_EXCEEDED = 8,
  PWMESH_INTERNAL = 9
} pwmesh_status;

/* A short name for a status, e.g. "truncated". */
const char* pwmesh_status_name(pwmesh_status status);

typedef struct pwmesh_asset pwmesh_asset;
typedef struct pwmesh_mesh pwmesh_mesh;

/* What the output buffers hold (pwmesh::OutputFormat). */
typedef enum pwmesh_output_format {
  PWMESH_OUTPUT_FLOAT32 = 0,  /* floats: positions and every attribute */
  PWMESH_OUTPUT_QUANTIZED = 1 /* the codec's integers plus how to dequantize them (pwmesh_quantized) */
} pwmesh_output_format;

typedef struct pwmesh_options {
  uint32_t max_vertices;  /* caps checked before any allocation */
  uint32_t max_triangles;
  pwmesh_output_format output_format;
  /* Output buffer memory; both NULL for the default (the index buffer is
     then the decoder's own triangle array, not a copy). */
  void* (*allocate)(void* user, size_t bytes, size_t alignment);
  void (*deallocate)(void* user, void* pointer, size_t bytes);
  void* user;
} pwmesh_options;

/* Fills the defaults (the same as pwmesh::LoaderOptions{}). */
void pwmesh_options_init(pwmesh_options* options);

/* ---- Assets: a .glb or .gltf and its progressive primitives ---- */

/* options may be NULL for the defaults. */
pwmesh_status pwmesh_asset_open_file(const char* path, const pwmesh_options* options, pwmesh_asset** out);
/* A .glb or .gltf in memory (copied); a .glb prefix holding the JSON chunk is enough. */
pwmesh_status pwmesh_asset_open_bytes(const uint8_t* data, size_t size, const pwmesh_options* options, pwmesh_asset** out);
void pwmesh_asset_destroy(pwmesh_asset* asset);
const char* pwmesh_asset_error(const pwmesh_asset* asset); /* "" when there was none */

/* For reading a .glb in ranges: bytes from the start that hold the JSON chunk (needs the first 20). */
pwmesh_status pwmesh_glb_prefix_size(const uint8_t* data, size_t size, uint64_t* out);

typedef struct pwmesh_primitive_info {
  uint32_t mesh;       /* index in the glTF meshes array */
  uint32_t primitive;  /* index in that mesh's primitives */
  uint32_t version;    /* the extension's version */
  int supported;       /* 1 if this loader decodes that version */
  uint32_t level_count;
} pwmesh_primitive_info;

typedef struct pwmesh_level_info {
  uint32_t vertex_count;
  uint32_t triangle_count;
  float error;
  uint32_t buffer_view;
  const char* uri;      /* "" for the .glb itself; valid while the asset (or mesh) lives */
  uint64_t byte_offset; /* in the .glb, or in the file uri names */
  uint64_t byte_length;
} pwmesh_level_info;

uint32_t pwmesh_asset_primitive_count(const pwmesh_asset* asset);
pwmesh_status pwmesh_asset_primitive_info(const pwmesh_asset* asset, uint32_t primitive, pwmesh_primitive_info* out);
pwmesh_status pwmesh_asset_level_info(const pwmesh_asset* asset, uint32_t primitive, uint32_t level, pwmesh_level_info* out);
/* The asset may be destroyed before the mesh. On failure *out is NULL if the
 * asset itself is unusable, else a mesh handle that only carries the message
 * (pwmesh_mesh_error); destroy it. */
pwmesh_status pwmesh_asset_create_mesh(pwmesh_asset* asset, uint32_t primitive, pwmesh_mesh** out);

/* ---- Meshes ---- */

/* Supplies a bufferView's bytes: sets *data and *size and returns 1, or returns 0
 * while they are not available. The bytes must stay valid during the call that
 * asked for them. */
typedef int (*pwmesh_buffer_view_callback)(void* user, uint32_t buffer_view, const uint8_t** data, size_t* size);

/* From the extension object's JSON text; callback may be NULL (then only decode_next works). */
pwmesh_status pwmesh_mesh_open_extension(const char* json, size_t json_size, pwmesh_buffer_view_callback callback,
                                         void* user, const pwmesh_options* options, pwmesh_mesh** out);
void pwmesh_mesh_destroy(pwmesh_mesh* mesh);
const char* pwmesh_mesh_error(const pwmesh_mesh* mesh); /* of the last failed call, "" if none */

uint32_t pwmesh_mesh_level_count(const pwmesh_mesh* mesh);
pwmesh_status pwmesh_mesh_level_info(const pwmesh_mesh* mesh, uint32_t level, pwmesh_level_info* out);
uint32_t pwmesh_mesh_decoded_levels(const pwmesh_mesh* mesh);
/* Exactly the bytes of level pwmesh_mesh_decoded_levels(mesh). */
pwmesh_status pwmesh_mesh_decode_next(pwmesh_mesh* mesh, const uint8_t* data, size_t size);
/* Every level up to and including `level`, from the asset's bytes or the callback. */
pwmesh_status pwmesh_mesh_decode_to(pwmesh_mesh* mesh, uint32_t level);
/* The coarsest level whose error is at most max_error. */
uint32_t pwmesh_mesh_level_for_error(const pwmesh_mesh* mesh, float max_error);

/* How the codec's integers for POSITION or one attribute become values
 * (pwmesh::QuantizedEncoding). */
typedef enum pwmesh_encoding {
  PWMESH_ENCODING_LINEAR = 0,    /* value[c] = offset[c] + scale[c] * q[c] */
  PWMESH_ENCODING_OCTAHEDRAL = 1 /* NORMAL, TANGENT: octahedral q[0], q[1]; a tangent's w sign in q[2] (1: +1, 0: -1) */
} pwmesh_encoding;

/* The PWMESH_OUTPUT_QUANTIZED data of POSITION or of one attribute
 * (pwmesh::QuantizedData, where its mapping to KHR_mesh_quantization is
 * described): stride integers of component_type per vertex, the first
 * `components` of them the codec's integers, the rest 0 (a vertex takes a
 * multiple of 4 bytes). All but data are also set with PWMESH_OUTPUT_FLOAT32. */
typedef struct pwmesh_quantized {
  const void* data;        /* NULL with PWMESH_OUTPUT_FLOAT32 */
  uint16_t component_type; /* glTF: 5120 BYTE, 5121 UNSIGNED_BYTE, 5122 SHORT, 5123 UNSIGNED_SHORT, 5125 UNSIGNED_INT */
  uint32_t components;
  uint32_t stride;
  pwmesh_encoding encoding;
  int bits;                /* bits per coded integer (0 for integer attributes) */
  float offset[4];         /* linear: value = float(q) * scale + offset in binary32, no fused multiply-add */
  float scale[4];
} pwmesh_quantized;

/* Pointers stay valid until the next decode call on the mesh. */
typedef struct pwmesh_mesh_view {
  uint32_t vertex_count;
  uint32_t triangle_count;
  const float* positions;             /* 3 per vertex, or NULL with PWMESH_OUTPUT_QUANTIZED */
  pwmesh_quantized quantized_positions; /* the grid integers (data set with PWMESH_OUTPUT_QUANTIZED) */
  const uint32_t* indices;            /* 3 per triangle; without an allocator, the decoder's own array */
  uint32_t attribute_count;
} pwmesh_mesh_view;

typedef struct pwmesh_attribute_view {
  const char* name;  /* NUL-terminated glTF semantic */
  uint32_t components;
  const float* data; /* components floats per vertex, or NULL with PWMESH_OUTPUT_QUANTIZED */
  uint16_t component_type; /* the accessor's glTF componentType */
  int normalized;
  uint32_t accessor; /* accessor index, or UINT32_MAX */
  pwmesh_quantized quantized; /* the coded integers (data set with PWMESH_OUTPUT_QUANTIZED) */
} pwmesh_attribute_view;

typedef struct pwmesh_mesh_delta {
  uint32_t first_level;
  uint32_t levels_decoded;
  uint32_t appended_vertices_first, appended_vertices_count;
  uint32_t changed_vertices_first, changed_vertices_count; /* the range of changed_vertex_list */
  const uint32_t* rewritten_triangles;                     /* ascending triangle slots */
  uint32_t rewritten_triangle_count;
  uint32_t appended_triangles_first, appended_triangles_count;
  const uint32_t* changed_vertex_list; /* ascending: old vertices whose positions a lifted level moved */
  uint32_t changed_vertex_count;
} pwmesh_mesh_delta;

void pwmesh_mesh_get_view(const pwmesh_mesh* mesh, pwmesh_mesh_view* out);
pwmesh_status pwmesh_mesh_get_attribute(const pwmesh_mesh* mesh, uint32_t index, pwmesh_attribute_view* out);
/* The index of the attribute with this name, or -1. */
int pwmesh_mesh_find_attribute(const pwmesh_mesh* mesh, const char* name);
void pwmesh_mesh_get_delta(const pwmesh_mesh* mesh, pwmesh_mesh_delta* out);

#ifdef __cplusplus
}
#endif

#endif /* PWMESH_C_H */
