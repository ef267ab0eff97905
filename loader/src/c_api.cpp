// The C API: thin wrappers that keep each call's error text on its handle.
#include "pwmesh/pwmesh_c.h"

#include <cstring>
#include <new>
#include <optional>

#include "pwmesh/loader.h"

struct pwmesh_asset {
  std::optional<pwmesh::ProgressiveAsset> asset;
  std::string error;
};

struct pwmesh_mesh {
  std::optional<pwmesh::ProgressiveMesh> mesh;
  std::string error;
};

namespace {

static_assert(PWMESH_INVALID_ARGUMENT == int(pwmesh::StatusCode::InvalidArgument) && PWMESH_TRUNCATED == int(pwmesh::StatusCode::Truncated) &&
                  PWMESH_CORRUPT == int(pwmesh::StatusCode::Corrupt) && PWMESH_INTERNAL == int(pwmesh::StatusCode::Internal),
              "pwmesh_status mirrors pwmesh::StatusCode");

pwmesh_status toC(pwmesh::StatusCode code) { return static_cast<pwmesh_status>(code); }

// Records a failure's text on the handle; returns its code.
template <class Handle>
pwmesh_status record(Handle* h, const pwmesh::Status& status) {
  if (h) {
    try {
      h->error = status.isOk() ? std::string() : status.message();
    } catch (...) {  // out of memory for the message: keep the code at least
      h->error.clear();
    }
  }
  return toC(status.code());
}

pwmesh::LoaderOptions toOptions(const pwmesh_options* o) {
  pwmesh::LoaderOptions options;
  if (!o) return options;
  options.limits.maxVertices = o->max_vertices;
  options.limits.maxTriangles = o->max_triangles;
  options.outputFormat = o->output_format == PWMESH_OUTPUT_QUANTIZED ? pwmesh::OutputFormat::Quantized : pwmesh::OutputFormat::Float32;
  options.allocator.allocate = o->allocate;
  options.allocator.deallocate = o->deallocate;
  options.allocator.user = o->user;
  return options;
}

void fillQuantized(const pwmesh::QuantizedData& q, pwmesh_quantized* out) {
  out->data = q.data;
  out->component_type = q.componentType;
  out->components = q.components;
  out->stride = q.stride;
  out->encoding = q.encoding == pwmesh::QuantizedEncoding::Octahedral ? PWMESH_ENCODING_OCTAHEDRAL : PWMESH_ENCODING_LINEAR;
  out->bits = q.bits;
  for (int c = 0; c < 4; ++c) {
    out->offset[c] = q.offset[c];
    out->scale[c] = q.scale[c];
  }
}

void fillLevel(const pwmesh::LevelInfo& l, pwmesh_level_info* out) {
  out->vertex_count = l.vertexCount;
  out->triangle_count = l.triangleCount;
  out->error = l.error;
  out->buffer_view = l.bufferView;
  out->uri = l.uri.c_str();
  out->byte_offset = l.byteOffset;
  out->byte_length = l.byteLength;
}

template <class Open>
pwmesh_status openAsset(pwmesh_asset** out, Open open) {
  if (!out) return PWMESH_INVALID_ARGUMENT;
  *out = new (std::nothrow) pwmesh_asset;
  if (!*out) return PWMESH_LIMIT_EXCEEDED;
  pwmesh::Result<pwmesh::ProgressiveAsset> asset = open();
  if (!asset) return record(*out, asset.status());
  (*out)->asset.emplace(std::move(*asset));
  return PWMESH_OK;
}

pwmesh_status adoptMesh(pwmesh::Result<pwmesh::ProgressiveMesh> mesh, pwmesh_mesh** out) {
  *out = new (std::nothrow) pwmesh_mesh;
  if (!*out) return PWMESH_LIMIT_EXCEEDED;
  if (!mesh) return record(*out, mesh.status());
  (*out)->mesh.emplace(std::move(*mesh));
  return PWMESH_OK;
}

bool usable(const pwmesh_mesh* m) { return m && m->mesh.has_value(); }

}  // namespace

extern "C" {

const char* pwmesh_status_name(pwmesh_status status) {
  if (status < PWMESH_OK || status > PWMESH_INTERNAL) return "Unknown";
  return pwmesh::statusCodeName(static_cast<pwmesh::StatusCode>(status));
}

void pwmesh_options_init(pwmesh_options* o) {
  if (!o) return;
  const pwmesh::LoaderOptions defaults;
  std::memset(o, 0, sizeof(*o));
  o->max_vertices = defaults.limits.maxVertices;
  o->max_triangles = defaults.limits.maxTriangles;
  o->output_format = PWMESH_OUTPUT_FLOAT32;
}

pwmesh_status pwmesh_asset_open_file(const char* path, const pwmesh_options* options, pwmesh_asset** out) {
  if (!path) return PWMESH_INVALID_ARGUMENT;
  return openAsset(out, [&] { return pwmesh::ProgressiveAsset::openFile(path, toOptions(options)); });
}

pwmesh_status pwmesh_asset_open_bytes(const uint8_t* data, size_t size, const pwmesh_options* options, pwmesh_asset** out) {
  return openAsset(out, [&] { return pwmesh::ProgressiveAsset::fromBytes(data, size, toOptions(options)); });
}

void pwmesh_asset_destroy(pwmesh_asset* asset) { delete asset; }

const char* pwmesh_asset_error(const pwmesh_asset* asset) { return asset ? asset->error.c_str() : "null asset"; }

pwmesh_status pwmesh_glb_prefix_size(const uint8_t* data, size_t size, uint64_t* out) {
  if (!out) return PWMESH_INVALID_ARGUMENT;
  pwmesh::Result<uint64_t> n = pwmesh::glbPrefixSize(data, size);
  if (!n) return toC(n.status().code());
  *out = *n;
  return PWMESH_OK;
}

uint32_t pwmesh_asset_primitive_count(const pwmesh_asset* asset) {
  return asset && asset->asset ? static_cast<uint32_t>(asset->asset->primitives().size()) : 0;
}

pwmesh_status pwmesh_asset_primitive_info(const pwmesh_asset* asset, uint32_t primitive, pwmesh_primitive_info* out) {
  if (!out || primitive >= pwmesh_asset_primitive_count(asset)) return PWMESH_INVALID_ARGUMENT;
  const pwmesh::PrimitiveInfo& p = asset->asset->primitives()[primitive];
  out->mesh = p.mesh;
  out->primitive = p.primitive;
  out->version = p.version;
  out->supported = p.supported() ? 1 : 0;
  out->level_count = static_cast<uint32_t>(p.levels.size());
  return PWMESH_OK;
}

pwmesh_status pwmesh_asset_level_info(const pwmesh_asset* asset, uint32_t primitive, uint32_t level, pwmesh_level_info* out) {
  if (!out || primitive >= pwmesh_asset_primitive_count(asset)) return PWMESH_INVALID_ARGUMENT;
  const pwmesh::PrimitiveInfo& p = asset->asset->primitives()[primitive];
  if (level >= p.levels.size()) return PWMESH_INVALID_ARGUMENT;
  fillLevel(p.levels[level], out);
  return PWMESH_OK;
}

pwmesh_status pwmesh_asset_create_mesh(pwmesh_asset* asset, uint32_t primitive, pwmesh_mesh** out) {
  if (!out) return PWMESH_INVALID_ARGUMENT;
  *out = nullptr;
  if (!asset || !asset->asset) return PWMESH_INVALID_ARGUMENT;
  // A failure's message goes on the new mesh handle, never on the shared asset.
  return adoptMesh(asset->asset->createMesh(primitive), out);
}

pwmesh_status pwmesh_mesh_open_extension(const char* json, size_t json_size, pwmesh_buffer_view_callback callback, void* user,
                                         const pwmesh_options* options, pwmesh_mesh** out) {
  if (!out || (!json && json_size)) return PWMESH_INVALID_ARGUMENT;
  *out = nullptr;
  try {
    pwmesh::BufferViewSource source;
    if (callback) {
      source = [callback, user](uint32_t view) -> pwmesh::ByteSpan {
        const uint8_t* data = nullptr;
        size_t size = 0;
        if (!callback(user, view, &data, &size) || !data) return {};
        return {data, size};
      };
    }
    return adoptMesh(pwmesh::ProgressiveMesh::fromExtensionJson(std::string_view(json ? json : "", json_size), source, toOptions(options)), out);
  } catch (...) {
    return PWMESH_LIMIT_EXCEEDED;
  }
}

void pwmesh_mesh_destroy(pwmesh_mesh* mesh) { delete mesh; }

const char* pwmesh_mesh_error(const pwmesh_mesh* mesh) { return mesh ? mesh->error.c_str() : "null mesh"; }

uint32_t pwmesh_mesh_level_count(const pwmesh_mesh* mesh) { return usable(mesh) ? mesh->mesh->levelCount() : 0; }

pwmesh_status pwmesh_mesh_level_info(const pwmesh_mesh* mesh, uint32_t level, pwmesh_level_info* out) {
  if (!out || level >= pwmesh_mesh_level_count(mesh)) return PWMESH_INVALID_ARGUMENT;
  fillLevel(mesh->mesh->level(level), out);
  return PWMESH_OK;
}

uint32_t pwmesh_mesh_decoded_levels(const pwmesh_mesh* mesh) { return usable(mesh) ? mesh->mesh->decodedLevels() : 0; }

pwmesh_status pwmesh_mesh_decode_next(pwmesh_mesh* mesh, const uint8_t* data, size_t size) {
  if (!usable(mesh)) return PWMESH_INVALID_ARGUMENT;
  return record(mesh, mesh->mesh->decodeNext(data, size));
}

pwmesh_status pwmesh_mesh_decode_to(pwmesh_mesh* mesh, uint32_t level) {
  if (!usable(mesh)) return PWMESH_INVALID_ARGUMENT;
  return record(mesh, mesh->mesh->decodeTo(level));
}

uint32_t pwmesh_mesh_level_for_error(const pwmesh_mesh* mesh, float max_error) {
  return usable(mesh) ? mesh->mesh->levelForError(max_error) : 0;
}

void pwmesh_mesh_get_view(const pwmesh_mesh* mesh, pwmesh_mesh_view* out) {
  if (!out) return;
  std::memset(out, 0, sizeof(*out));
  if (!usable(mesh)) return;
  const pwmesh::MeshView v = mesh->mesh->view();
  out->vertex_count = v.vertexCount;
  out->triangle_count = v.triangleCount;
  out->positions = v.positions;
  fillQuantized(v.quantizedPositions, &out->quantized_positions);
  out->indices = v.indices;
  out->attribute_count = static_cast<uint32_t>(v.attributeCount);
}

pwmesh_status pwmesh_mesh_get_attribute(const pwmesh_mesh* mesh, uint32_t index, pwmesh_attribute_view* out) {
  if (!out || !usable(mesh)) return PWMESH_INVALID_ARGUMENT;
  const pwmesh::MeshView v = mesh->mesh->view();
  if (index >= v.attributeCount) return PWMESH_INVALID_ARGUMENT;
  const pwmesh::AttributeView& a = v.attributes[index];
  out->name = a.name.data();  // the stream header's std::string: NUL-terminated
  out->components = a.components;
  out->data = a.data;
  out->component_type = a.componentType;
  out->normalized = a.normalized ? 1 : 0;
  out->accessor = a.accessor;
  fillQuantized(a.quantized, &out->quantized);
  return PWMESH_OK;
}

int pwmesh_mesh_find_attribute(const pwmesh_mesh* mesh, const char* name) {
  if (!name || !usable(mesh)) return -1;
  const pwmesh::MeshView v = mesh->mesh->view();
  for (size_t a = 0; a < v.attributeCount; ++a)
    if (v.attributes[a].name == name) return static_cast<int>(a);
  return -1;
}

void pwmesh_mesh_get_delta(const pwmesh_mesh* mesh, pwmesh_mesh_delta* out) {
  if (!out) return;
  std::memset(out, 0, sizeof(*out));
  if (!usable(mesh)) return;
  const pwmesh::MeshDelta d = mesh->mesh->delta();
  out->first_level = d.firstLevel;
  out->levels_decoded = d.levelsDecoded;
  out->appended_vertices_first = d.appendedVertices.first;
  out->appended_vertices_count = d.appendedVertices.count;
  out->changed_vertices_first = d.changedVertices.first;
  out->changed_vertices_count = d.changedVertices.count;
  out->rewritten_triangles = d.rewrittenTriangles;
  out->rewritten_triangle_count = d.rewrittenTriangleCount;
  out->appended_triangles_first = d.appendedTriangles.first;
  out->appended_triangles_count = d.appendedTriangles.count;
  out->changed_vertex_list = d.changedVertexList;
  out->changed_vertex_count = d.changedVertexCount;
}

}  // extern "C"
