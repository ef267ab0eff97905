// ProgressiveMesh: StreamDecoder plus output buffers kept up to date level by
// level. A level only appends wedges and rewrites some triangle slots, so the
// output is patched with exactly what changed (the same delta engines get).
#include <algorithm>
#include <new>

#include "bit_sorter.h"
#include "extension_json.h"
#include "gltf_json_scan.h"
#include "output_buffer.h"
#include "quantized_output.h"
#include "pwmesh/codec/attribute_coding.h"
#include "pwmesh/codec/stream_decoder.h"
#include "pwmesh/loader.h"

namespace pwmesh {

using detail::OutputBuffer;

struct ProgressiveMesh::State {
  PrimitiveInfo info;
  LoaderOptions options;
  std::function<ByteSpan(uint32_t level)> levelSource;
  codec::StreamDecoder decoder;
  bool broken = false;  // the codec threw (out of memory) mid-level: its state is not trustworthy

  // One format's buffers are used, the other's stay empty.
  OutputBuffer<float> positions;
  OutputBuffer<uint8_t> quantizedPositions;     // bytes, laid out as positionLayout says
  OutputBuffer<uint32_t> indices;               // only with a user allocator (see sharesIndices)
  std::vector<OutputBuffer<float>> attributes;  // per stream attribute
  std::vector<OutputBuffer<uint8_t>> quantizedAttributes;  // per stream attribute, bytes as attributeViews[a].quantized says
  std::vector<int> attributeOffsets;            // its first integer within a wedge's coded values
  QuantizedData positionLayout;
  std::vector<AttributeView> attributeViews;
  uint32_t vertexCount = 0, triangleCount = 0;  // of the output

  MeshDelta delta;
  std::vector<uint32_t> rewritten;   // old triangle slots the delta rewrote (then sorted, unique)
  BitSorter rewrittenOrder;       // sorts them in endDelta
  std::vector<uint32_t> changed;     // old output vertices a lifted level moved, this delta (then sorted, unique)
  BitSorter changedOrder;            // sorts them in endDelta
  std::vector<uint8_t> movedMark;    // collectMovedOutput's scratch, per vertex

  explicit State(const LoaderOptions& o)
      : options(o), decoder(o.limits), positions(o.allocator), quantizedPositions(o.allocator), indices(o.allocator) {}

  bool floatOutput() const { return options.outputFormat == OutputFormat::Float32; }
  // Without a user allocator the index buffer is the decoder's own corner
  // array, which already holds exactly the glTF indices: no copy, and a
  // peak a third lower. With one (e.g. mapped GPU memory, which the decoder
  // should not read back from) the indices are copied there.
  bool sharesIndices() const { return options.allocator.allocate == nullptr; }
  const uint32_t* decoderCorners() const {
    const codec::MeshState& mesh = decoder.mesh();
    return mesh.hasWedges() ? mesh.cornerWedges.data() : mesh.triangles.data();
  }

  // Room for `level`'s output. Exactly that (decodeTo knows where it stops),
  // or `geometric`ally more, up to the last level's declared size (decodeNext
  // grows level by level).
  Status reserveOutput(uint32_t level, bool geometric = false) {
    const LevelInfo& last = info.levels.back();
    const size_t vertices = info.levels[level].vertexCount, triangles = info.levels[level].triangleCount;
    const size_t limitVertices = geometric ? last.vertexCount : vertices, limitTriangles = geometric ? last.triangleCount : triangles;
    if (!sharesIndices()) PWMESH_RETURN_IF_ERROR(indices.reserve(3 * triangles, 3 * limitTriangles));
    if (floatOutput()) {
      PWMESH_RETURN_IF_ERROR(positions.reserve(3 * vertices, 3 * limitVertices));
      for (size_t a = 0; a < attributes.size(); ++a) {
        const size_t n = decoder.header().attributes[a].components;
        PWMESH_RETURN_IF_ERROR(attributes[a].reserve(n * vertices, n * limitVertices));
        // reserve may have moved the buffer: the view must follow it now, not
        // at the next updateOutput, which a level that fails never reaches.
        attributeViews[a].data = attributes[a].data();
      }
    } else {
      const size_t p = positionLayout.vertexBytes();
      PWMESH_RETURN_IF_ERROR(quantizedPositions.reserve(p * vertices, p * limitVertices));
      for (size_t a = 0; a < quantizedAttributes.size(); ++a) {
        const size_t n = attributeViews[a].quantized.vertexBytes();
        PWMESH_RETURN_IF_ERROR(quantizedAttributes[a].reserve(n * vertices, n * limitVertices));
        attributeViews[a].quantized.data = quantizedAttributes[a].data();  // as above
      }
    }
    return Status::ok();
  }

  // decodeTo: the output and the decoder's own mesh, sized once for the target.
  // Who reserves what: reserveOutput the output buffers, StreamDecoder::reserveFor its mesh and scratch.
  // Only capacity changes, so running out of memory here leaves the mesh as
  // it was: a status, and the caller may try a nearer level.
  // Its own handler only names the level in the message; building that
  // message can itself run out of memory, which decodeTo's handler takes.
  Status reserveTarget(uint32_t level) {
    try {
      decoder.reserveFor(level);
      return reserveOutput(level);
    } catch (const std::bad_alloc&) {
      return outOfMemory("reserving room for level " + std::to_string(level));
    }
  }

  // Level 0's header must describe the same levels as the extension JSON.
  Status checkHeader(const uint8_t* data, size_t size) {
    Result<codec::StreamHeader> header = codec::readStreamHeader(data, size, options.limits);
    if (!header) return header.status().withContext("level 0");
    if (header->levels.size() != info.levels.size())
      return Status(StatusCode::Corrupt, "the stream has " + std::to_string(header->levels.size()) +
                                             " levels but the extension JSON lists " + std::to_string(info.levels.size()));
    for (size_t k = 0; k < info.levels.size(); ++k) {
      const codec::LevelEntry& e = header->levels[k];
      const LevelInfo& l = info.levels[k];
      if (e.wedgeCount != l.vertexCount || e.triangleCount != l.triangleCount || e.byteLength != l.byteLength)
        return Status(StatusCode::Corrupt, "level " + std::to_string(k) + ": the stream header and the extension JSON disagree on its counts");
    }
    positionLayout = detail::positionLayout(header->grid);
    return Status::ok();
  }

  void setUpAttributes() {
    const codec::StreamHeader& h = decoder.header();
    int offset = 0;
    for (const codec::AttributeDescriptor& d : h.attributes) {
      attributes.emplace_back(options.allocator);
      quantizedAttributes.emplace_back(options.allocator);
      attributeOffsets.push_back(offset);
      offset += d.codedComponents();
      AttributeView v;
      v.components = d.components;
      v.componentType = d.componentType;
      v.normalized = d.normalized;
      for (const auto& [name, accessor] : info.attributes)
        if (name == d.name) v.accessor = accessor;
      v.quantized = detail::attributeLayout(d);
      attributeViews.push_back(v);
    }
    // Names point into the decoder's header, which no longer changes.
    for (size_t a = 0; a < h.attributes.size(); ++a) attributeViews[a].name = h.attributes[a].name;
  }

  // Appends to `changed` the output vertices (wedges) below w0 whose position
  // the last level moved back (lifting), and returns the lowest, or w0 when
  // none moved.
  uint32_t collectMovedOutput(uint32_t w0) {
    const codec::MeshState& mesh = decoder.mesh();
    const std::vector<uint32_t>& lifted = decoder.liftedVertices();
    if (lifted.empty()) return w0;
    uint32_t lowest = w0;
    const size_t before = changed.size();
    if (!mesh.hasWedges()) {
      for (uint32_t v : lifted)
        if (v < w0) changed.push_back(v);
    } else {
      // A vertex has a wedge per seam side: find them through a mark per vertex.
      movedMark.assign(mesh.vertexCount(), 0);
      for (uint32_t v : lifted) movedMark[v] = 1;
      for (uint32_t w = 0; w < w0; ++w)
        if (movedMark[mesh.wedgeVertex[w]]) changed.push_back(w);
      codec::releaseMemory(movedMark);
    }
    for (size_t i = before; i < changed.size(); ++i) lowest = std::min(lowest, changed[i]);
    return lowest;
  }

  // Brings the output from (vertexCount, triangleCount) to the decoder's mesh.
  void updateOutput(const std::vector<uint32_t>& rewrittenSlots) {
    const codec::MeshState& mesh = decoder.mesh();
    const codec::QuantGrid& grid = decoder.header().grid;
    const uint32_t w1 = mesh.wedgeCount();
    // A lifted level moved old vertices back: positions are written again
    // from the lowest of them on (the ones between keep their values).
    const uint32_t w0 = collectMovedOutput(vertexCount);
    const uint32_t f0 = triangleCount, f1 = mesh.triangleCount();
    if (floatOutput()) {
      for (uint32_t w = w0; w < w1; ++w) {
        const uint32_t v = mesh.hasWedges() ? mesh.wedgeVertex[w] : w;
        const int32_t* q = &mesh.positions[3 * size_t(v)];
        for (int k = 0; k < 3; ++k) positions[3 * size_t(w) + k] = grid.dequantize(k, q[k]);
      }
      positions.resize(3 * size_t(w1));
      for (size_t a = 0; a < attributes.size(); ++a) {
        const codec::AttributeDescriptor& d = decoder.header().attributes[a];
        const uint32_t a0 = vertexCount;  // attributes never move
        float* out = attributes[a].data() + size_t(a0) * d.components;
        codec::dequantizeAttribute(d, firstCoded(a, a0), mesh.attributeStride, w1 - a0, out);
        if (d.name.rfind("WEIGHTS_", 0) == 0) renormalize(out, w1 - a0, d.components);
        attributes[a].resize(size_t(w1) * d.components);
        attributeViews[a].data = attributes[a].data();
      }
    } else {
      detail::storeQuantizedPositions(positionLayout, mesh.positions.data(), mesh.hasWedges() ? mesh.wedgeVertex.data() : nullptr, w0, w1,
                                      quantizedPositions.data());
      quantizedPositions.resize(size_t(w1) * positionLayout.vertexBytes());
      for (size_t a = 0; a < quantizedAttributes.size(); ++a) {
        QuantizedData& layout = attributeViews[a].quantized;
        detail::storeQuantized(layout, firstCoded(a, 0), size_t(mesh.attributeStride), vertexCount, w1, quantizedAttributes[a].data());
        quantizedAttributes[a].resize(size_t(w1) * layout.vertexBytes());
        layout.data = quantizedAttributes[a].data();
      }
    }
    if (!sharesIndices()) {
      const uint32_t* corners = decoderCorners();
      indices.resize(3 * size_t(f1));
      auto copyTriangle = [&](uint32_t t) { std::copy_n(&corners[3 * size_t(t)], 3, &indices[3 * size_t(t)]); };
      for (uint32_t t : rewrittenSlots) copyTriangle(t);
      for (uint32_t t = f0; t < f1; ++t) copyTriangle(t);
    }
    vertexCount = w1;
    triangleCount = f1;
  }

  // Attribute a's coded integers of wedge w (wedges follow every attributeStride integers).
  const int32_t* firstCoded(size_t a, uint32_t w) const {
    const codec::MeshState& mesh = decoder.mesh();
    return mesh.wedgeValues.data() + size_t(w) * size_t(mesh.attributeStride) + size_t(attributeOffsets[a]);
  }

  static void renormalize(float* weights, size_t count, int components) {
    for (size_t i = 0; i < count; ++i) {
      float* w = weights + i * size_t(components);
      float sum = 0;
      for (int c = 0; c < components; ++c) sum += w[c];
      if (sum > 0)
        for (int c = 0; c < components; ++c) w[c] /= sum;
    }
  }

  void beginDelta() {
    delta = MeshDelta();
    delta.firstLevel = decoder.levelsDecoded();
    delta.appendedVertices.first = vertexCount;
    delta.appendedTriangles.first = triangleCount;
    rewritten.clear();
    changed.clear();
  }

  void endDelta() {
    rewrittenOrder.sortUnique(rewritten);
    delta.appendedVertices.count = vertexCount - delta.appendedVertices.first;
    delta.appendedTriangles.count = triangleCount - delta.appendedTriangles.first;
    // Only vertices that existed before this delta count as changed; later
    // ones are in appendedVertices whatever happened to them.
    changed.erase(std::remove_if(changed.begin(), changed.end(), [&](uint32_t w) { return w >= delta.appendedVertices.first; }), changed.end());
    changedOrder.sortUnique(changed);
    delta.changedVertexList = changed.empty() ? nullptr : changed.data();
    delta.changedVertexCount = static_cast<uint32_t>(changed.size());
    delta.changedVertices = changed.empty() ? IndexRange{} : IndexRange{changed.front(), changed.back() + 1 - changed.front()};
    delta.rewrittenTriangleCount = static_cast<uint32_t>(rewritten.size());
    delta.rewrittenTriangles = rewritten.empty() ? nullptr : rewritten.data();
  }

  // Decodes level decoder.levelsDecoded() from its bytes and updates the output.
  Status decodeLevel(const uint8_t* data, size_t size) {
    if (broken) return Status(StatusCode::Internal, "an earlier decode ran out of memory; this mesh cannot go on");
    const uint32_t k = decoder.levelsDecoded();
    if (k >= info.levels.size()) return Status(StatusCode::InvalidArgument, "every level is already decoded");
    const LevelInfo& level = info.levels[k];
    const std::string name = "level " + std::to_string(k);
    if (!data && size) return Status(StatusCode::InvalidArgument, name + ": null bytes");
    if (size < level.byteLength)
      return Status(StatusCode::Truncated, name + " needs " + std::to_string(level.byteLength) + " bytes, got " + std::to_string(size));
    if (size > level.byteLength)
      return Status(StatusCode::InvalidArgument, name + " is " + std::to_string(level.byteLength) + " bytes, got " + std::to_string(size));
    try {
      if (k == 0) {
        PWMESH_RETURN_IF_ERROR(checkHeader(data, size));
        PWMESH_RETURN_IF_ERROR(reserveOutput(0));
        PWMESH_RETURN_IF_ERROR(decoder.decodeBase(data, size));
        setUpAttributes();
        PWMESH_RETURN_IF_ERROR(reserveOutput(0));  // the attribute buffers, known only now
        updateOutput({});
      } else {
        // A user allocator may refuse (a budget): ask it first, so that the
        // mesh stays at level k-1 and can try again. Otherwise grow the output
        // first too, before the level's working buffers grow, except for the
        // last level: after it the decoder drops them, and the output grows
        // after it (a lower peak; failing then is running out of memory).
        // Growing it after every level put fandisk's peak, streamed level by
        // level, in the second-to-last one: 3.06 x the final mesh, now 2.99 x.
        const bool afterLevel = sharesIndices() && k + 1 == info.levels.size();
        if (!afterLevel) PWMESH_RETURN_IF_ERROR(reserveOutput(k, /*geometric=*/true));
        PWMESH_RETURN_IF_ERROR(decoder.decodeNext(data, size));
        if (afterLevel) {
          const Status grown = reserveOutput(k, /*geometric=*/true);
          if (!grown) {
            broken = true;
            return grown.withContext(name);
          }
        }
        const std::vector<uint32_t>& slots = decoder.rewrittenTriangles();
        updateOutput(slots);
        rewrittenOrder.cover(delta.appendedTriangles.first);
        if (decoder.mesh().lifting) changedOrder.cover(delta.appendedVertices.first);  // only lifting moves old vertices
        for (uint32_t t : slots)
          if (t < delta.appendedTriangles.first) rewritten.push_back(t);
      }
    } catch (const std::bad_alloc&) {
      broken = true;
      return outOfMemory(name);
    }
    ++delta.levelsDecoded;
    return Status::ok();
  }
};

ProgressiveMesh::ProgressiveMesh(std::unique_ptr<State> state) : state_(std::move(state)) {}
ProgressiveMesh::ProgressiveMesh(ProgressiveMesh&&) noexcept = default;
ProgressiveMesh& ProgressiveMesh::operator=(ProgressiveMesh&&) noexcept = default;
ProgressiveMesh::~ProgressiveMesh() = default;

Result<ProgressiveMesh> ProgressiveMesh::create(PrimitiveInfo info, const LoaderOptions& options,
                                                std::function<ByteSpan(uint32_t level)> levelSource) {
  if (!info.supported())
    return Status(StatusCode::UnsupportedVersion, "extension version " + std::to_string(info.version) +
                                                      " is not supported (this loader reads " + std::to_string(kExtensionVersion) +
                                                      "): use the primitive's fallback");
  if (info.levels.empty()) return Status(StatusCode::InvalidArgument, "the primitive has no levels");
  if ((options.allocator.allocate == nullptr) != (options.allocator.deallocate == nullptr))
    return Status(StatusCode::InvalidArgument, "give both allocator functions or neither");
  try {
    auto state = std::make_unique<State>(options);
    state->info = std::move(info);
    state->levelSource = std::move(levelSource);
    state->beginDelta();
    state->endDelta();
    return ProgressiveMesh(std::move(state));
  } catch (const std::bad_alloc&) {
    return outOfMemory();
  }
}

Result<ProgressiveMesh> ProgressiveMesh::fromExtensionJson(std::string_view extensionJson, BufferViewSource source,
                                                           const LoaderOptions& options) {
  try {
    const std::string where = kExtensionName;
    Result<detail::KeptJson> json = detail::parseExtensionText(extensionJson.data(), extensionJson.data() + extensionJson.size(), where);
    if (!json) return json.status();
    PrimitiveInfo info;
    PWMESH_RETURN_IF_ERROR(detail::parseExtensionObject(*json, where, options.limits, info));
    std::vector<uint32_t> views;
    for (const LevelInfo& l : info.levels) views.push_back(l.bufferView);
    std::function<ByteSpan(uint32_t)> levelSource;
    if (source) levelSource = [source = std::move(source), views](uint32_t level) { return source(views[level]); };
    return create(std::move(info), options, std::move(levelSource));
  } catch (const std::exception& e) {
    return Status(StatusCode::Internal, std::string("unexpected failure: ") + e.what());
  }
}

const PrimitiveInfo& ProgressiveMesh::info() const { return state_->info; }
uint32_t ProgressiveMesh::levelCount() const { return static_cast<uint32_t>(state_->info.levels.size()); }
const LevelInfo& ProgressiveMesh::level(uint32_t index) const {
  static const LevelInfo kNoLevel;
  return index < state_->info.levels.size() ? state_->info.levels[index] : kNoLevel;
}
uint32_t ProgressiveMesh::decodedLevels() const { return state_->decoder.levelsDecoded(); }

// Both decode calls catch what the level's own handler cannot: running out of
// memory while building a message. No exception leaves the API.
Status ProgressiveMesh::decodeNext(const uint8_t* data, size_t size) {
  State& s = *state_;
  s.beginDelta();
  Status status;
  try {
    status = s.decodeLevel(data, size);
  } catch (const std::bad_alloc&) {
    status = outOfMemory();
  }
  s.endDelta();
  return status;
}

Status ProgressiveMesh::decodeTo(uint32_t target) {
  State& s = *state_;
  s.beginDelta();
  Status status;
  try {
    if (target >= levelCount()) {
      status = Status(StatusCode::InvalidArgument, "level " + std::to_string(target) + " does not exist (" +
                                                       std::to_string(levelCount()) + " levels)");
    } else if (!s.levelSource && decodedLevels() <= target) {
      status = Status(StatusCode::InvalidArgument, "this mesh has no byte source: pass each level to decodeNext");
    } else {
      // Reserve the output for the target once, rather than growing per level.
      if (decodedLevels() <= target && decodedLevels() > 0) status = s.reserveTarget(target);
      while (status && decodedLevels() <= target) {
        const uint32_t k = decodedLevels();
        const ByteSpan bytes = s.levelSource(k);
        if (bytes.size < s.info.levels[k].byteLength) {
          const std::string& uri = s.info.levels[k].uri;
          status = Status(StatusCode::Truncated, "level " + std::to_string(k) + (uri.empty() ? "" : " (" + uri + ")") + ": only " + std::to_string(bytes.size) + " of its " +
                                                     std::to_string(s.info.levels[k].byteLength) + " bytes are available");
          break;
        }
        status = s.decodeLevel(bytes.data, static_cast<size_t>(s.info.levels[k].byteLength));
        if (status && k == 0 && target > 0) status = s.reserveTarget(target);
      }
    }
  } catch (const std::bad_alloc&) {
    status = outOfMemory();
  }
  s.endDelta();
  return status;
}

uint32_t ProgressiveMesh::levelForError(float maxError) const {
  const std::vector<LevelInfo>& levels = state_->info.levels;
  for (uint32_t k = 0; k < levels.size(); ++k)
    if (levels[k].error <= maxError) return k;
  return levelCount() - 1;
}

MeshView ProgressiveMesh::view() const {
  const State& s = *state_;
  MeshView v;
  v.vertexCount = s.vertexCount;
  v.triangleCount = s.triangleCount;
  if (s.vertexCount > 0) {
    v.positions = s.floatOutput() ? s.positions.data() : nullptr;
    v.quantizedPositions = s.positionLayout;
    v.quantizedPositions.data = s.floatOutput() ? nullptr : s.quantizedPositions.data();
    v.indices = s.sharesIndices() ? s.decoderCorners() : s.indices.data();
    v.attributes = s.attributeViews.data();
    v.attributeCount = s.attributeViews.size();
  }
  return v;
}

MeshDelta ProgressiveMesh::delta() const { return state_->delta; }

size_t ProgressiveMesh::memoryBytes() const {
  const State& s = *state_;
  size_t n = s.positions.capacityBytes() + s.quantizedPositions.capacityBytes() + s.indices.capacityBytes();
  for (const auto& a : s.attributes) n += a.capacityBytes();
  for (const auto& a : s.quantizedAttributes) n += a.capacityBytes();
  return n + s.decoder.memoryBytes() + 4 * s.rewritten.capacity() + s.rewrittenOrder.memoryBytes() + s.changedOrder.memoryBytes() +
         4 * s.changed.capacity();
}

const AttributeView* MeshView::findAttribute(std::string_view name) const {
  for (size_t a = 0; a < attributeCount; ++a)
    if (attributes[a].name == name) return &attributes[a];
  return nullptr;
}

}  // namespace pwmesh
