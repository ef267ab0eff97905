// pwmesh loader: the library engines embed to decode EXT_mesh_progressive_wavelet
// primitives level by level, straight into buffers ready for upload.
//
// Two ways in:
//   * ProgressiveAsset opens a .glb or .gltf (a file, or bytes in memory, or only
//     the first bytes of a .glb up to its JSON chunk) and lists every progressive
//     primitive with the byte range of each level, so that levels can be fetched
//     lazily (HTTP Range requests, one file per level, mmap).
//   * ProgressiveMesh::fromExtensionJson takes just the extension object's JSON
//     text and a callback that hands over bufferView bytes, for engines that
//     already parse glTF with tinygltf, fastgltf or cgltf.
//
// Then ProgressiveMesh decodes: decodeNext(bytes) as each level's bytes arrive,
// or decodeTo(level) when they are all at hand. After every call view() gives
// the current mesh (positions, attributes by glTF name, uint32 indices) and
// delta() what changed, so an engine can patch its GPU buffers. The vertex data
// comes as floats, or (LoaderOptions::outputFormat) as the codec's integers
// with their dequantization parameters, ready for KHR_mesh_quantization.
//
// Rules shared by every function here:
//   * Errors are values (Status, Result<T> from status.h). Nothing throws.
//   * Every byte is untrusted. Counts are checked against LoaderOptions::limits
//     before anything is allocated; output buffers never exceed the counts the
//     stream declares for its last level: decodeTo sizes them for its target,
//     decodeNext grows them by half at a time (to at most 1.5 times what the
//     level decoded declares). A level that fails to decode
//     leaves the mesh exactly as it was after the previous level.
//   * No global state. A ProgressiveAsset is immutable once opened and may be
//     shared by threads; each ProgressiveMesh is used by one thread at a time,
//     and independent meshes decode on different threads concurrently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pwmesh/codec/format.h"
#include "pwmesh/status.h"

namespace pwmesh {

constexpr const char* kExtensionName = "EXT_mesh_progressive_wavelet";
// The extension's `version` this loader decodes (the bitstream major version).
// Primitives with another version are listed but cannot be decoded: use the
// primitive's fallback accessors instead.
constexpr uint32_t kExtensionVersion = codec::kVersionMajor;

// Caps on what a stream may declare; checked before any allocation.
using DecodeLimits = codec::DecodeLimits;

// A non-owning run of bytes.
struct ByteSpan {
  const uint8_t* data = nullptr;
  size_t size = 0;
};

// Where output buffers (positions, attributes, indices) come from, e.g. mapped
// GPU memory. Leave both functions null for operator new / delete: the index
// buffer is then the decoder's own triangle array, shared rather than copied.
// The codec's own working state (about as large again) uses the standard allocator.
struct Allocator {
  // `bytes` of memory aligned to `alignment` (a power of two, at most 16), or
  // nullptr to refuse (the decode call then fails with StatusCode::LimitExceeded).
  void* (*allocate)(void* user, size_t bytes, size_t alignment) = nullptr;
  // Frees what allocate returned; `bytes` is the size that was asked for.
  void (*deallocate)(void* user, void* pointer, size_t bytes) = nullptr;
  void* user = nullptr;
};

// What the output buffers hold.
enum class OutputFormat : uint8_t {
  // Floats: POSITION as 3 floats per vertex, every attribute as floats (see
  // AttributeView). The default.
  Float32,
  // The codec's integers and, per attribute, how to turn them into values (see
  // QuantizedData): for engines that dequantize in shaders, as with
  // KHR_mesh_quantization. Smaller, and no per-vertex arithmetic in the loader.
  // MeshView::positions and AttributeView::data are then nullptr.
  Quantized,
};

struct LoaderOptions {
  DecodeLimits limits;
  Allocator allocator;
  OutputFormat outputFormat = OutputFormat::Float32;
};

// One level of a progressive primitive, as the extension JSON declares it.
struct LevelInfo {
  uint32_t vertexCount = 0;    // glTF vertices after this level
  uint32_t triangleCount = 0;  // triangles after this level
  float error = 0;             // Hausdorff distance to the last level, in mesh units (0 for the last)
  uint32_t bufferView = 0;     // the glTF bufferView holding the level's bytes
  // Where the bytes are: `uri` empty means the .glb file itself (its binary
  // chunk), and byteOffset is then an offset in the .glb file, ready for an
  // HTTP Range request; otherwise `uri` is the external buffer's uri as written
  // in the glTF (relative to it) and byteOffset an offset in that file ("data:"
  // for a base64 buffer inside the JSON, decoded when the asset opens). For a
  // mesh made by fromExtensionJson, uri is empty and byteOffset is the offset
  // in the stream (the sum of the earlier levels' byteLength).
  std::string uri;
  uint64_t byteOffset = 0;
  uint64_t byteLength = 0;
};

// One primitive that carries the extension.
struct PrimitiveInfo {
  uint32_t mesh = 0;       // index in the glTF `meshes` array
  uint32_t primitive = 0;  // index in that mesh's `primitives`
  uint32_t version = 0;    // the extension's `version`
  std::vector<LevelInfo> levels;  // empty when the version is not supported
  // The extension's `attributes`: glTF semantic -> accessor index, POSITION included.
  std::vector<std::pair<std::string, uint32_t>> attributes;

  bool supported() const { return version == kExtensionVersion; }
};

// How the codec's integers for POSITION or one attribute become values.
enum class QuantizedEncoding : uint8_t {
  // value[c] = offset[c] + scale[c] * q[c] (JOINTS_n and other integer
  // attributes: offset 0, scale 1, the integers themselves).
  Linear,
  // NORMAL, TANGENT: q[0], q[1] are an octahedral map of the unit vector, of
  // `bits` each (decode as the spec's A.9 says, or with
  // codec::decodeOctahedral from pwmesh/codec/attribute_coding.h); a TANGENT's
  // q[2] is its w sign, 1 for +1 and 0 for -1. offset and scale are 0.
  Octahedral,
};

// glTF componentType codes, as QuantizedData::componentType uses them.
constexpr uint16_t kComponentByte = 5120, kComponentUnsignedByte = 5121, kComponentShort = 5122,
                   kComponentUnsignedShort = 5123, kComponentUnsignedInt = 5125, kComponentFloat = 5126;

// The Quantized output of POSITION or of one attribute: per vertex `stride`
// integers of `componentType`, the first `components` carrying the codec's
// integers, the rest 0 so that a vertex takes a multiple of 4 bytes (glTF's
// vertex stride rule). Everything but `data` describes the stream and is also
// set with OutputFormat::Float32, where data is nullptr.
//
// With KHR_mesh_quantization (componentType and the accessor's `normalized`
// false): POSITION takes the node transform translation = offset, scale =
// scale (the same for the three axes); a TEXCOORD_n takes a KHR_texture_transform
// with offset = (offset[0], offset[1]) and scale = (scale[0], scale[1]); an
// attribute with offset 0 and scale 1 / (2^bits - 1) and bits 8 or 16 is a glTF
// normalized UNSIGNED_BYTE / UNSIGNED_SHORT as it is. POSITION is
// UNSIGNED_SHORT for at most 16 bits and UNSIGNED_INT above (no longer valid
// KHR_mesh_quantization: dequantize in a shader). KHR_mesh_quantization has no
// octahedral normals: decode them in a shader, or use Float32 output.
struct QuantizedData {
  const void* data = nullptr;  // stride integers per vertex (Quantized output), else nullptr
  uint16_t componentType = kComponentUnsignedShort;
  uint32_t components = 0;  // integers per vertex that carry values: 3 for POSITION, 2 for NORMAL, 3 for TANGENT
  uint32_t stride = 0;      // integers per vertex in data, at least components
  QuantizedEncoding encoding = QuantizedEncoding::Linear;
  int bits = 0;             // bits per coded integer: the position grid's Q, an attribute's bits (0 for integer attributes)
  // Linear: value[c] = offset[c] + scale[c] * q[c], in binary32 as
  // float(q) * scale + offset without fused multiply-add: this is exactly the
  // Float32 output (WEIGHTS_n: before the Float32 output's renormalization to
  // a sum of 1).
  float offset[4] = {0, 0, 0, 0};
  float scale[4] = {0, 0, 0, 0};

  // Bytes per vertex in data (stride times the componentType's size): a
  // multiple of 4, the glTF byteStride of the buffer.
  size_t vertexBytes() const;
  // The integer q[c] of vertex `vertex`, whatever the componentType (data must be set).
  int64_t value(uint32_t vertex, uint32_t c) const;
};

// One decoded vertex attribute (every attribute except POSITION). With
// OutputFormat::Float32, as floats: dequantized, normals and tangents decoded
// from octahedral, integers (JOINTS_n, integer custom attributes) exact, and
// WEIGHTS_n renormalized to sum to 1. With OutputFormat::Quantized, `quantized`
// holds the integers and data is nullptr.
struct AttributeView {
  std::string_view name;      // glTF semantic: NORMAL, TEXCOORD_0, COLOR_0, TANGENT, JOINTS_0, WEIGHTS_0, _CUSTOM...
  uint32_t components = 0;    // floats per vertex, 1..4
  const float* data = nullptr;  // components floats per vertex (Float32 output), else nullptr
  QuantizedData quantized;
  // How the asset wants it presented: the glTF componentType and normalized
  // flag the stream records for it (those of its accessor), and the accessor's
  // index from the extension's attribute map (UINT32_MAX if not listed).
  uint16_t componentType = 5126;
  bool normalized = false;
  uint32_t accessor = UINT32_MAX;
};

// The mesh after the levels decoded so far, one glTF vertex per codec wedge.
// Pointers stay valid until the next decode call or until the mesh is destroyed.
struct MeshView {
  uint32_t vertexCount = 0;
  uint32_t triangleCount = 0;
  const float* positions = nullptr;  // 3 per vertex (OutputFormat::Float32), else nullptr
  QuantizedData quantizedPositions;  // the grid integers; data only with OutputFormat::Quantized
  // 3 per triangle, counter-clockwise. Without an Allocator it points into the
  // decoder's own mesh (no copy); with one, into a buffer from it.
  const uint32_t* indices = nullptr;
  const AttributeView* attributes = nullptr;
  size_t attributeCount = 0;

  // The attribute with this glTF name, or nullptr.
  const AttributeView* findAttribute(std::string_view name) const;
};

struct IndexRange {
  uint32_t first = 0;
  uint32_t count = 0;
};

// What the last decodeNext or decodeTo changed, for engines that patch their
// GPU buffers instead of re-uploading them:
//   * vertices appendedVertices.first.. are new: upload them (all attributes,
//     in either OutputFormat; a vertex's bytes never change once written);
//   * changedVertexList[i] (ascending, all below appendedVertices.first) are
//     existing vertices whose positions changed: a level of a lifted stream
//     (bitstream 6, kFlagLifting) moves old vertices back by the lifting update
//     step. Re-upload their positions (attributes never change), or the whole
//     range changedVertices, which spans them. Both are empty for streams
//     without lifting;
//   * triangle slots rewrittenTriangles[i] (all below appendedTriangles.first)
//     now hold other indices: a refinement rewrites the slots of the triangles it
//     replaces with the first triangles of each new fan;
//   * triangles appendedTriangles.first.. are new (the rest of the fans).
// Whether to patch or to re-upload the index buffer: see ProgressiveMesh::delta().
struct MeshDelta {
  uint32_t firstLevel = 0;     // the first level this call decoded
  uint32_t levelsDecoded = 0;  // how many levels it decoded (0: nothing changed)
  IndexRange appendedVertices;
  IndexRange changedVertices;  // from the first to the last of changedVertexList
  const uint32_t* changedVertexList = nullptr;  // ascending vertex indices; empty unless the stream lifts
  uint32_t changedVertexCount = 0;
  const uint32_t* rewrittenTriangles = nullptr;  // ascending triangle slots
  uint32_t rewrittenTriangleCount = 0;
  IndexRange appendedTriangles;
};

// Supplies the bytes of a glTF bufferView, or an empty span while they are not
// available (decodeTo then stops with StatusCode::Truncated). The bytes must stay
// valid until the decode call that asked for them returns.
using BufferViewSource = std::function<ByteSpan(uint32_t bufferView)>;

// A progressive primitive being decoded. Move-only; one thread at a time.
class ProgressiveMesh {
 public:
  // From the extension object's JSON text, e.g. `{"version":1,"levels":[...],"attributes":{...}}`
  // as tinygltf keeps it in Primitive::extensions. `source` hands over bufferView
  // bytes for decodeTo; it may be empty if the caller only uses decodeNext.
  [[nodiscard]] static Result<ProgressiveMesh> fromExtensionJson(std::string_view extensionJson, BufferViewSource source = {},
                                                                 const LoaderOptions& options = {});

  ProgressiveMesh(ProgressiveMesh&&) noexcept;
  ProgressiveMesh& operator=(ProgressiveMesh&&) noexcept;
  ProgressiveMesh(const ProgressiveMesh&) = delete;
  ProgressiveMesh& operator=(const ProgressiveMesh&) = delete;
  ~ProgressiveMesh();

  const PrimitiveInfo& info() const;
  uint32_t levelCount() const;
  const LevelInfo& level(uint32_t index) const;  // an all-zero LevelInfo if index >= levelCount()
  // Levels decoded so far: 0 before the base mesh, levelCount() when complete.
  uint32_t decodedLevels() const;

  // Decodes level decodedLevels() from exactly that level's bytes (level 0's
  // include the stream header). Fails with Truncated if `size` is short, with
  // InvalidArgument if it is long or every level is decoded, and with Corrupt if
  // the bytes do not decode; the mesh then stays as it was.
  [[nodiscard]] Status decodeNext(const uint8_t* data, size_t size);
  [[nodiscard]] Status decodeNext(ByteSpan bytes) { return decodeNext(bytes.data, bytes.size); }

  // Decodes every level up to and including `level`, taking bytes from the
  // source (the asset's buffers, or the BufferViewSource). Stops at the first
  // level whose bytes are missing (Truncated) or bad; the levels before it stay
  // decoded and delta() covers them. A level already decoded is a no-op: levels
  // never go back. Output buffers are sized for `level` once, up front.
  [[nodiscard]] Status decodeTo(uint32_t level);

  // The coarsest level whose error is at most maxError (the last level if none is).
  uint32_t levelForError(float maxError) const;

  // The mesh after decodedLevels() levels (empty before the base mesh).
  MeshView view() const;
  // What the last decodeNext / decodeTo changed; valid until the next decode
  // call. How to upload it (measured by bench/loader_bench.cpp on the shared
  // models, 12-bit positions):
  //   * Vertex buffers only grow: upload appendedVertices, nothing else.
  //   * The index buffer: re-upload it whole after each level, in one write.
  //     Patching sends only about two thirds of those bytes, but as one small
  //     write per rewritten triangle (about 190,000 writes over feline's 32
  //     levels), which is slower even as plain memcpy; and the lowest rewritten
  //     slot is near 0 at every level, so uploading "from the first dirty slot"
  //     saves nothing. Patch only where scattered writes are cheap (persistently
  //     mapped memory, a compute-shader scatter).
  MeshDelta delta() const;

  // Bytes held: the output buffers plus the codec's working state.
  size_t memoryBytes() const;

 private:
  friend class ProgressiveAsset;
  struct State;
  // `levelSource` returns a level's bytes, or an empty span when they are not at hand.
  static Result<ProgressiveMesh> create(PrimitiveInfo info, const LoaderOptions& options,
                                        std::function<ByteSpan(uint32_t level)> levelSource);
  explicit ProgressiveMesh(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// A glTF asset's progressive primitives and, where it has them, their bytes.
class ProgressiveAsset {
 public:
  // Reads a .glb or .gltf file, and the external buffers (.bin) that hold
  // levels, relative to it. Missing level bytes are not an error here (a file
  // cut short, a missing .bin): decoding stops at the first level without them.
  [[nodiscard]] static Result<ProgressiveAsset> openFile(const std::string& path, const LoaderOptions& options = {});

  // A .glb or .gltf already in memory; the bytes are copied. For a .glb, a
  // prefix is enough as long as it holds the whole JSON chunk (see
  // glbPrefixSize): levels beyond the bytes given are fetched by the caller and
  // passed to decodeNext. External buffers are not read: their levels too are
  // the caller's to fetch (LevelInfo::uri and byteOffset say where).
  [[nodiscard]] static Result<ProgressiveAsset> fromBytes(const uint8_t* data, size_t size, const LoaderOptions& options = {});

  ProgressiveAsset(ProgressiveAsset&&) noexcept;
  ProgressiveAsset& operator=(ProgressiveAsset&&) noexcept;
  ProgressiveAsset(const ProgressiveAsset&) = delete;
  ProgressiveAsset& operator=(const ProgressiveAsset&) = delete;
  ~ProgressiveAsset();

  // Every primitive with the extension, in document order (mesh, then primitive).
  const std::vector<PrimitiveInfo>& primitives() const;
  // A decoder for primitives()[index]. Its decodeTo reads the asset's bytes; the
  // mesh keeps them alive and may outlive the asset. UnsupportedVersion for an
  // extension version this loader does not read.
  [[nodiscard]] Result<ProgressiveMesh> createMesh(size_t index) const;
  // The bytes of one level if the asset holds them all, else an empty span.
  ByteSpan levelBytes(size_t primitiveIndex, uint32_t level) const;

 private:
  struct State;
  explicit ProgressiveAsset(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// For reading a .glb in ranges: given at least its first 20 bytes, how many
// bytes from the start hold the header and the whole JSON chunk.
[[nodiscard]] Result<uint64_t> glbPrefixSize(const uint8_t* data, size_t size);

}  // namespace pwmesh
