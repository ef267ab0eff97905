// pwmesh loader for JavaScript: the WebAssembly build of pwmesh::loader
// (pwmesh_loader.wasm, built from the same sources by cmake/pwmesh_wasm.cmake)
// behind a small API. It runs in browsers and in Node, and needs nothing else.
//
//   import { createDecoder } from './pwmesh_loader.mjs';
//   const decoder = await createDecoder(fetch('pwmesh_loader.wasm'));   // or the bytes, or a WebAssembly.Module
//   const { status, mesh } = decoder.openExtension(primitive.extensions.EXT_mesh_progressive_wavelet);
//   const decoded = mesh.decodeNext(levelBytes);   // as each level's bytes arrive; decoded.ok, .message
//   const view = mesh.view();                      // typed arrays over the decoded mesh
//   const update = mesh.update();                  // or only the slices that level changed
//
// createWorkerDecoder runs the same decoder in a worker (pwmesh_worker.mjs),
// with the same calls returning promises, so that decoding never blocks the
// thread that draws.
//
// Errors are values: every call that can fail returns a status object
// { ok, code, name, message }, with the codes of pwmesh_c.h. A failed decode
// keeps the last good level. Only misuse (a destroyed handle, a bad argument
// type) throws.
//
// Handles own WebAssembly memory: call destroy() when done with one. Should
// the module run out of memory within the limits (see createDecoder), it
// aborts: that call throws, and the decoder must not be used again.

const PTR = 4;  // wasm32

// The byte offsets of the C API's structs; loader/wasm/struct_layout.cpp
// checks each of them when the module is built.
const OPTIONS = { size: 24, maxVertices: 0, maxTriangles: 4, outputFormat: 8 };
const QUANTIZED = { size: 56, data: 0, componentType: 4, components: 8, stride: 12, encoding: 16, bits: 20, offset: 24, scale: 40 };
const PRIMITIVE_INFO = { size: 20, mesh: 0, primitive: 4, version: 8, supported: 12, levelCount: 16 };
const LEVEL_INFO = { size: 40, vertexCount: 0, triangleCount: 4, error: 8, bufferView: 12, uri: 16, byteOffset: 24, byteLength: 32 };
const MESH_VIEW = { size: 76, vertexCount: 0, triangleCount: 4, positions: 8, quantizedPositions: 12, indices: 68, attributeCount: 72 };
const ATTRIBUTE_VIEW = { size: 80, name: 0, components: 4, data: 8, componentType: 12, normalized: 16, accessor: 20, quantized: 24 };
const MESH_DELTA = {
  size: 48, firstLevel: 0, levelsDecoded: 4, appendedVerticesFirst: 8, appendedVerticesCount: 12,
  changedVerticesFirst: 16, changedVerticesCount: 20, rewrittenTriangles: 24, rewrittenTriangleCount: 28,
  appendedTrianglesFirst: 32, appendedTrianglesCount: 36, changedVertexList: 40, changedVertexCount: 44,
};

/** The codes of pwmesh_status (pwmesh_c.h). */
export const StatusCode = Object.freeze({
  OK: 0, INVALID_ARGUMENT: 1, IO_ERROR: 2, PARSE_ERROR: 3, UNSUPPORTED: 4, TRUNCATED: 5, CORRUPT: 6,
  UNSUPPORTED_VERSION: 7, LIMIT_EXCEEDED: 8, INTERNAL: 9,
});
const OK = StatusCode.OK;

// The typed array of each glTF componentType the quantized output uses.
const COMPONENT_ARRAYS = { 5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array };

// What the standalone module imports: WASI calls that only its unused file
// code and abort() could reach. A page has no files, so they fail (ENOSYS).
function wasiStubs(getMemory) {
  const ENOSYS = 52;
  return {
    env: { emscripten_notify_memory_growth() {} },
    wasi_snapshot_preview1: {
      proc_exit(code) {
        throw new Error(`pwmesh: the WebAssembly loader aborted (exit code ${code})`);
      },
      fd_write(fd, iovs, iovCount, written) {
        // Only abort messages are written; count them as written and drop them.
        const view = new DataView(getMemory().buffer);
        let total = 0;
        for (let i = 0; i < iovCount; ++i) total += view.getUint32(iovs + 8 * i + 4, true);
        view.setUint32(written, total, true);
        return 0;
      },
      fd_read: () => ENOSYS,
      fd_close: () => ENOSYS,
      fd_seek: () => ENOSYS,
    },
  };
}

async function compileModule(source) {
  source = await source;
  if (source instanceof WebAssembly.Module) return source;
  if (typeof Response !== 'undefined' && source instanceof Response) {
    if (!source.ok) throw new Error(`pwmesh: could not fetch the WebAssembly loader (HTTP ${source.status})`);
    return WebAssembly.compile(await source.arrayBuffer());
  }
  return WebAssembly.compile(source);
}

/**
 * Instantiates the WebAssembly loader. `source` is the module's bytes
 * (ArrayBuffer or typed array), a WebAssembly.Module, a fetch Response, or a
 * promise of one of them.
 *
 * `limits` caps what any stream may declare, checked before anything is
 * allocated. The defaults keep a hostile file within wasm32's memory (a
 * decoder peaks near 110 bytes per vertex): 4 Mi vertices, 8 Mi triangles.
 * Larger values are clamped to 16 Mi: the decoder's largest array holds up
 * to 128 integers per vertex, and 16 Mi × 128 still fits wasm32's 32-bit size_t.
 */
export async function createDecoder(source, { maxVertices = 1 << 22, maxTriangles = 1 << 23 } = {}) {
  const module = await compileModule(source);
  let memory = null;
  const instance = await WebAssembly.instantiate(module, wasiStubs(() => memory));
  memory = instance.exports.memory;
  instance.exports._initialize();
  return new Decoder(instance.exports, { maxVertices, maxTriangles });
}

class Decoder {
  constructor(exports, limits) {
    this.wasm = exports;
    // The options the open calls pass, for float and for quantized output:
    // the limits, and the default allocator.
    // Indexed by pwmesh_output_format: 0 float, 1 quantized.
    const cap = (n) => Math.max(0, Math.min(n, 1 << 24));
    this.options = [0, 1].map((format) => {
      const pointer = exports.malloc(OPTIONS.size);
      if (!pointer) throw new Error('pwmesh: out of WebAssembly memory');
      exports.pwmesh_options_init(pointer);
      const d = new DataView(exports.memory.buffer);
      d.setUint32(pointer + OPTIONS.maxVertices, cap(limits.maxVertices), true);
      d.setUint32(pointer + OPTIONS.maxTriangles, cap(limits.maxTriangles), true);
      d.setUint32(pointer + OPTIONS.outputFormat, format, true);
      return pointer;
    });
    this.encoder = new TextEncoder();
    this.textDecoder = new TextDecoder();
  }

  optionsFor(quantized) { return this.options[quantized ? 1 : 0]; }

  // Views over the module's memory, made again after every call that may have grown it.
  u8() { return new Uint8Array(this.wasm.memory.buffer); }
  data() { return new DataView(this.wasm.memory.buffer); }

  string(pointer) {
    if (!pointer) return '';
    const bytes = this.u8();
    let end = pointer;
    while (bytes[end] !== 0) ++end;
    return this.textDecoder.decode(bytes.subarray(pointer, end));
  }

  status(code, message = '') {
    return { ok: code === OK, code, name: this.string(this.wasm.pwmesh_status_name(code)), message };
  }

  // Returns fn(pointer, size)'s status code, with `bytes` copied into the
  // module's memory; LIMIT_EXCEEDED when they do not fit.
  withBytes(bytes, fn) {
    const view = toBytes(bytes);
    const pointer = this.wasm.malloc(Math.max(1, view.byteLength));
    if (!pointer) return StatusCode.LIMIT_EXCEEDED;
    try {
      this.u8().set(view, pointer);
      return fn(pointer, view.byteLength);
    } finally {
      this.wasm.free(pointer);
    }
  }

  // Runs fn(pointer) with `size` scratch bytes (zeroed), for a struct or an out-parameter.
  withScratch(size, fn) {
    const pointer = this.wasm.malloc(size);
    if (!pointer) throw new Error('pwmesh: out of WebAssembly memory');
    try {
      this.u8().fill(0, pointer, pointer + size);
      return fn(pointer);
    } finally {
      this.wasm.free(pointer);
    }
  }

  /**
   * For reading a .glb in ranges: from its first 20 bytes (or more), how many
   * bytes from the start hold its JSON chunk. Returns { status, size }.
   */
  glbPrefixSize(bytes) {
    return this.withScratch(8, (out) => {
      const code = this.withBytes(bytes, (pointer, size) => this.wasm.pwmesh_glb_prefix_size(pointer, size, out));
      return { status: this.status(code), size: code === OK ? Number(this.data().getBigUint64(out, true)) : 0 };
    });
  }

  /**
   * Opens a .glb (or a prefix of one that holds its JSON chunk) from memory.
   * Returns { status, asset }; asset is null on failure. With `quantized`,
   * its meshes output the codec's integers instead of floats (see view()).
   */
  openAsset(bytes, { quantized = false } = {}) {
    return this.withScratch(PTR, (out) => {
      const code = this.withBytes(bytes, (pointer, size) => this.wasm.pwmesh_asset_open_bytes(pointer, size, this.optionsFor(quantized), out));
      const { status, handle } = this.adopt(code, this.data().getUint32(out, true), this.wasm.pwmesh_asset_error, this.wasm.pwmesh_asset_destroy);
      return { status, asset: handle ? new Asset(this, handle) : null };
    });
  }

  /**
   * Opens one primitive from its EXT_mesh_progressive_wavelet object (parsed,
   * or as JSON text), for callers that parse glTF themselves. Its levels are
   * then fed with decodeNext. Returns { status, mesh }; mesh is null on
   * failure. `quantized` as for openAsset.
   */
  openExtension(extension, { quantized = false } = {}) {
    return this.withScratch(PTR, (out) => {
      const code = this.withBytes(this.encoder.encode(extensionJson(extension)), (pointer, size) =>
        this.wasm.pwmesh_mesh_open_extension(pointer, size, 0, 0, this.optionsFor(quantized), out));
      return this.adoptMesh(code, this.data().getUint32(out, true));
    });
  }

  adoptMesh(code, handle) {
    const adopted = this.adopt(code, handle, this.wasm.pwmesh_mesh_error, this.wasm.pwmesh_mesh_destroy);
    return { status: adopted.status, mesh: adopted.handle ? new ProgressiveMesh(this, adopted.handle) : null };
  }

  // A new handle from an open call: kept on success; on failure its message
  // is read and it is destroyed (the C API makes one to carry the message).
  adopt(code, handle, error, destroy) {
    if (code === OK) return { status: this.status(OK), handle };
    const message = handle ? this.string(error(handle)) : 'out of memory';
    if (handle) destroy(handle);
    return { status: this.status(code, message), handle: 0 };
  }

  readLevel(pointer) {
    const d = this.data();
    return {
      vertexCount: d.getUint32(pointer + LEVEL_INFO.vertexCount, true),
      triangleCount: d.getUint32(pointer + LEVEL_INFO.triangleCount, true),
      error: d.getFloat32(pointer + LEVEL_INFO.error, true),
      bufferView: d.getUint32(pointer + LEVEL_INFO.bufferView, true),
      uri: this.string(d.getUint32(pointer + LEVEL_INFO.uri, true)),
      byteOffset: Number(d.getBigUint64(pointer + LEVEL_INFO.byteOffset, true)),
      byteLength: Number(d.getBigUint64(pointer + LEVEL_INFO.byteLength, true)),
    };
  }
}

// The extension object as JSON text (it may be given parsed or as text).
function extensionJson(extension) {
  return typeof extension === 'string' ? extension : JSON.stringify(extension);
}

function toBytes(bytes) {
  if (bytes instanceof Uint8Array) return bytes;
  if (ArrayBuffer.isView(bytes)) return new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes instanceof ArrayBuffer) return new Uint8Array(bytes);
  throw new TypeError('pwmesh: expected an ArrayBuffer or a typed array');
}

// A C API handle: live() is it, or throws once destroy() has freed it.
class Handle {
  constructor(decoder, handle, kind, destroyFunction) {
    this.decoder = decoder;
    this.handle = handle;
    this.kind = kind;
    this.destroyFunction = destroyFunction;
  }

  live() {
    if (!this.handle) throw new Error(`pwmesh: the ${this.kind} was destroyed`);
    return this.handle;
  }

  destroy() {
    if (this.handle) this.destroyFunction(this.handle);
    this.handle = 0;
  }
}

/** A .glb and its progressive primitives. */
class Asset extends Handle {
  constructor(decoder, handle) {
    super(decoder, handle, 'asset', decoder.wasm.pwmesh_asset_destroy);
  }

  /** The progressive primitives: { mesh, primitive, version, supported, levels: [level info] }. */
  primitives() {
    const wasm = this.decoder.wasm;
    const count = wasm.pwmesh_asset_primitive_count(this.live());
    const out = [];
    for (let p = 0; p < count; ++p) {
      let levelCount = 0;
      const info = this.decoder.withScratch(PRIMITIVE_INFO.size, (pointer) => {
        wasm.pwmesh_asset_primitive_info(this.handle, p, pointer);
        const d = this.decoder.data();
        levelCount = d.getUint32(pointer + PRIMITIVE_INFO.levelCount, true);
        return {
          mesh: d.getUint32(pointer + PRIMITIVE_INFO.mesh, true),
          primitive: d.getUint32(pointer + PRIMITIVE_INFO.primitive, true),
          version: d.getUint32(pointer + PRIMITIVE_INFO.version, true),
          supported: d.getInt32(pointer + PRIMITIVE_INFO.supported, true) !== 0,
          levels: [],
        };
      });
      for (let k = 0; k < levelCount; ++k)
        info.levels.push(this.decoder.withScratch(LEVEL_INFO.size, (pointer) => {
          wasm.pwmesh_asset_level_info(this.handle, p, k, pointer);
          return this.decoder.readLevel(pointer);
        }));
      out.push(info);
    }
    return out;
  }

  /** A decoder for primitive `index` of primitives(): { status, mesh }. */
  createMesh(index) {
    return this.decoder.withScratch(PTR, (out) => {
      const code = this.decoder.wasm.pwmesh_asset_create_mesh(this.live(), index, out);
      return this.decoder.adoptMesh(code, this.decoder.data().getUint32(out, true));
    });
  }

}

/** One progressive primitive, decoded level by level. */
class ProgressiveMesh extends Handle {
  constructor(decoder, handle) {
    super(decoder, handle, 'mesh', decoder.wasm.pwmesh_mesh_destroy);
  }

  result(code) {
    const message = code === OK ? '' : this.decoder.string(this.decoder.wasm.pwmesh_mesh_error(this.handle));
    return this.decoder.status(code, message);
  }

  get levelCount() { return this.decoder.wasm.pwmesh_mesh_level_count(this.live()); }
  get decodedLevels() { return this.decoder.wasm.pwmesh_mesh_decoded_levels(this.live()); }

  /** Level k's counts, byte range and error, from the extension's JSON. */
  level(k) {
    return this.decoder.withScratch(LEVEL_INFO.size, (pointer) => {
      const code = this.decoder.wasm.pwmesh_mesh_level_info(this.live(), k, pointer);
      return code === OK ? this.decoder.readLevel(pointer) : null;
    });
  }

  /** Decodes level `decodedLevels` from exactly its bytes. */
  decodeNext(bytes) {
    this.live();
    return this.result(this.decoder.withBytes(bytes, (pointer, size) => this.decoder.wasm.pwmesh_mesh_decode_next(this.handle, pointer, size)));
  }

  /** Decodes every level up to `level` (meshes made by Asset.createMesh). */
  decodeTo(level) {
    return this.result(this.decoder.wasm.pwmesh_mesh_decode_to(this.live(), level));
  }

  /** The coarsest level whose error is at most maxError. */
  levelForError(maxError) {
    return this.decoder.wasm.pwmesh_mesh_level_for_error(this.live(), maxError);
  }

  /**
   * The decoded mesh: { vertexCount, triangleCount, positions, indices,
   * quantizedPositions, attributes: [{ name, components, data, componentType,
   * normalized, accessor, quantized }] }.
   *
   * With float output, positions and each attribute's data are Float32Arrays,
   * and quantizedPositions and quantized describe the integers without data.
   * With quantized output (openAsset's or openExtension's `quantized`),
   * positions and data are null, and quantizedPositions and quantized hold
   * { data, componentType, components, stride, encoding, bits, offset, scale }:
   * `stride` integers per vertex of the glTF componentType (data is the typed
   * array of that type), the first `components` of them coded; encoding
   * 'linear' means value[c] = offset[c] + scale[c] * q[c], and 'octahedral' a
   * normal or tangent (pwmesh_c.h, pwmesh_quantized).
   *
   * The arrays are views into WebAssembly memory, without a copy: they are
   * valid until the next call on any handle of this decoder. Copy what must
   * be kept (slice()).
   */
  view() {
    const decoder = this.decoder;
    const wasm = decoder.wasm;
    return decoder.withScratch(Math.max(MESH_VIEW.size, ATTRIBUTE_VIEW.size), (pointer) => {
      wasm.pwmesh_mesh_get_view(this.live(), pointer);
      const d = decoder.data();
      const vertexCount = d.getUint32(pointer + MESH_VIEW.vertexCount, true);
      const triangleCount = d.getUint32(pointer + MESH_VIEW.triangleCount, true);
      const positions = d.getUint32(pointer + MESH_VIEW.positions, true);
      const indices = d.getUint32(pointer + MESH_VIEW.indices, true);
      const attributeCount = d.getUint32(pointer + MESH_VIEW.attributeCount, true);
      const quantizedPositions = this.readQuantized(pointer + MESH_VIEW.quantizedPositions, vertexCount);
      const attributes = [];
      for (let a = 0; a < attributeCount; ++a) {
        if (wasm.pwmesh_mesh_get_attribute(this.handle, a, pointer) !== OK) continue;
        const e = decoder.data();
        const components = e.getUint32(pointer + ATTRIBUTE_VIEW.components, true);
        const data = e.getUint32(pointer + ATTRIBUTE_VIEW.data, true);
        attributes.push({
          name: decoder.string(e.getUint32(pointer + ATTRIBUTE_VIEW.name, true)),
          components,
          data: data ? new Float32Array(wasm.memory.buffer, data, vertexCount * components) : null,
          componentType: e.getUint16(pointer + ATTRIBUTE_VIEW.componentType, true),
          normalized: e.getInt32(pointer + ATTRIBUTE_VIEW.normalized, true) !== 0,
          accessor: e.getUint32(pointer + ATTRIBUTE_VIEW.accessor, true),
          quantized: this.readQuantized(pointer + ATTRIBUTE_VIEW.quantized, vertexCount),
        });
      }
      const buffer = wasm.memory.buffer;
      return {
        vertexCount,
        triangleCount,
        positions: positions ? new Float32Array(buffer, positions, 3 * vertexCount) : null,
        indices: new Uint32Array(buffer, indices, 3 * triangleCount),
        quantizedPositions,
        attributes,
      };
    });
  }

  // A pwmesh_quantized struct at `pointer`, with its data as a typed array over `vertexCount` vertices.
  readQuantized(pointer, vertexCount) {
    const d = this.decoder.data();
    const componentType = d.getUint16(pointer + QUANTIZED.componentType, true);
    const stride = d.getUint32(pointer + QUANTIZED.stride, true);
    const data = d.getUint32(pointer + QUANTIZED.data, true);
    const Type = COMPONENT_ARRAYS[componentType];
    const floats = (at) => [0, 1, 2, 3].map((c) => d.getFloat32(pointer + at + 4 * c, true));
    return {
      data: data && Type ? new Type(this.decoder.wasm.memory.buffer, data, vertexCount * stride) : null,
      componentType,
      components: d.getUint32(pointer + QUANTIZED.components, true),
      stride,
      encoding: d.getInt32(pointer + QUANTIZED.encoding, true) === 1 ? 'octahedral' : 'linear',
      bits: d.getInt32(pointer + QUANTIZED.bits, true),
      offset: floats(QUANTIZED.offset),
      scale: floats(QUANTIZED.scale),
    };
  }

  /**
   * What the last decode call changed, for incremental GPU updates:
   * { firstLevel, levelsDecoded, appendedVertices: { first, count },
   *   changedVertices: { first, count }, changedVertexList, rewrittenTriangles,
   *   appendedTriangles: { first, count } }. The two lists are copies.
   */
  delta() {
    const decoder = this.decoder;
    return decoder.withScratch(MESH_DELTA.size, (pointer) => {
      decoder.wasm.pwmesh_mesh_get_delta(this.live(), pointer);
      const d = decoder.data();
      const u32 = (field) => d.getUint32(pointer + MESH_DELTA[field], true);
      const list = (field, countField) =>
        new Uint32Array(decoder.wasm.memory.buffer, u32(field), u32(countField)).slice();
      return {
        firstLevel: u32('firstLevel'),
        levelsDecoded: u32('levelsDecoded'),
        appendedVertices: { first: u32('appendedVerticesFirst'), count: u32('appendedVerticesCount') },
        changedVertices: { first: u32('changedVerticesFirst'), count: u32('changedVerticesCount') },
        changedVertexList: list('changedVertexList', 'changedVertexCount'),
        rewrittenTriangles: list('rewrittenTriangles', 'rewrittenTriangleCount'),
        appendedTriangles: { first: u32('appendedTrianglesFirst'), count: u32('appendedTrianglesCount') },
      };
    });
  }

  /**
   * What the last decode call changed, as the slices a renderer uploads
   * (levelUpdate below): built from view() and delta(). The slices are views
   * into WebAssembly memory, valid until the next call on this decoder; with
   * `copy` they are copies, which can be transferred to another thread.
   */
  update({ copy = false } = {}) {
    return levelUpdate(this.view(), this.delta(), copy);
  }
}

/**
 * The slices of a decoded mesh that its last decode changed, from view() and
 * delta(), for a renderer that keeps GPU buffers at the last level's size:
 *
 *   { vertexCount, triangleCount,
 *     vertices: { first, count, attributes: [{ name, components, stride, data }] },
 *     moved:    null, or { first, count, data },
 *     indices:  { first, data },
 *     bounds:   null, or { min: [x, y, z], max: [x, y, z], center: [x, y, z], radius } }
 *
 * `vertices` holds the appended vertices of every attribute, POSITION first
 * (`stride` values per vertex, of which the first `components` are used: floats, or the
 * quantized integers). `moved` holds the positions of the vertices from the
 * first to the last that a lifted level moved (the range delta()'s
 * changedVertices spans; those between are unchanged and harmless to
 * rewrite). `indices` holds the triangles from the lowest rewritten or
 * appended one to the last, `first` counting triangles: a level rewrites slots
 * all over the mesh, and one range beats a call per triangle. `bounds` are
 * those of the decoded vertices (float output only): the buffers' undecoded
 * tail would spoil a bounds computed over them.
 */
function levelUpdate(view, delta, copy) {
  const take = (array, from, to) => (copy ? array.slice(from, to) : array.subarray(from, to));
  const sources = [
    { name: 'POSITION', components: 3, data: view.positions, quantized: view.quantizedPositions },
    ...view.attributes,
  ].map((a) => ({ name: a.name, components: a.components, stride: a.data ? a.components : a.quantized.stride, data: a.data || a.quantized.data }));
  const { first, count } = delta.appendedVertices;
  const vertices = {
    first, count,
    attributes: sources.map((a) => ({ name: a.name, components: a.components, stride: a.stride, data: take(a.data, first * a.stride, (first + count) * a.stride) })),
  };
  const position = sources[0];
  const changed = delta.changedVertices;
  const moved = changed.count === 0 ? null
    : { first: changed.first, count: changed.count, data: take(position.data, changed.first * position.stride, (changed.first + changed.count) * position.stride) };
  const rewritten = delta.rewrittenTriangles;
  const appended = delta.appendedTriangles;
  const lowest = rewritten.length ? Math.min(rewritten[0], appended.first) : appended.first;
  const indices = { first: lowest, data: take(view.indices, 3 * lowest, 3 * view.triangleCount) };
  return {
    vertexCount: view.vertexCount, triangleCount: view.triangleCount,
    vertices, moved, indices, bounds: view.positions ? boundsOf(view.positions, view.vertexCount) : null,
  };
}

// The box of the first `count` points, and a sphere about its centre holding them all.
function boundsOf(positions, count) {
  if (count === 0) return null;
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < 3 * count; i += 3)
    for (let k = 0; k < 3; ++k) {
      const x = positions[i + k];
      if (x < min[k]) min[k] = x;
      if (x > max[k]) max[k] = x;
    }
  const center = [0, 1, 2].map((k) => 0.5 * (min[k] + max[k]));
  let radius2 = 0;
  for (let i = 0; i < 3 * count; i += 3) {
    const dx = positions[i] - center[0], dy = positions[i + 1] - center[1], dz = positions[i + 2] - center[2];
    radius2 = Math.max(radius2, dx * dx + dy * dy + dz * dz);
  }
  return { min, max, center, radius: Math.sqrt(radius2) };
}

/**
 * The same decoder in workers (pwmesh_worker.mjs), so that decoding never
 * blocks the thread that draws. `workers` is one Worker running
 * pwmesh_worker.mjs, or an array of them (a pool: each new mesh goes to the
 * worker with the fewest open meshes, so primitives decode in parallel). In a
 * page: `new Worker(new URL('./pwmesh_worker.mjs', import.meta.url), { type: 'module' })`;
 * in Node, a node:worker_threads Worker. `source` and `limits` are as for
 * createDecoder; the module is compiled once, here, and handed to each worker.
 *
 * Its openExtension(extension, { quantized }) resolves to { status, mesh },
 * and openAsset(bytes, { quantized }) to { status, asset }: the asset has
 * primitives() and destroy(), and createMesh(index) resolves to { status, mesh }.
 * The mesh has levelCount, level(k), decodedLevels, decodeNext(bytes)
 * (resolves to a status; the bytes are copied, so the caller's stay usable),
 * decodeTo(level) (meshes of an asset), levelForError(maxError) (resolves to a
 * level), update() (what the last decode call changed, as
 * ProgressiveMesh.update gives it, or null after a failure) and destroy(). A
 * call rejects only on misuse, when a worker's module aborted, or once its
 * worker died or was stopped by terminate().
 */
export async function createWorkerDecoder(workers, source, limits = {}) {
  const module = await compileModule(source);
  const connections = (Array.isArray(workers) ? workers : [workers]).map((worker, index) => new WorkerConnection(worker, index));
  if (connections.length === 0) throw new TypeError('pwmesh: createWorkerDecoder needs at least one worker');
  await Promise.all(connections.map((c) => c.call('init', { module, limits })));
  return new WorkerDecoder(connections);
}

// The bytes to post to a worker: a copy, so that transferring it leaves the
// caller's bytes usable (a Node Buffer's slice() would not be a copy).
function copyOf(bytes) {
  return new Uint8Array(toBytes(bytes));
}

// Requests to one worker, each answered by the reply with its id.
class WorkerConnection {
  constructor(worker, index) {
    this.worker = worker;
    this.index = index;
    this.pending = new Map();  // request id -> { resolve, reject }
    this.nextId = 1;
    this.handles = 0;          // open meshes and assets, for spreading new ones over a pool
    this.dead = null;          // the error that stopped the worker, once it has
    const receive = (reply) => {
      const call = this.pending.get(reply.id);
      if (!call) return;
      this.pending.delete(reply.id);
      if (reply.error !== undefined) call.reject(new Error(`pwmesh worker: ${reply.error}`));
      else call.resolve(reply);
    };
    if (typeof worker.on === 'function') {  // node:worker_threads
      worker.on('message', receive);
      worker.on('error', (error) => this.stop(error));
      worker.on('exit', (code) => this.stop(new Error(`pwmesh worker: it exited (code ${code})`)));
    } else {
      worker.addEventListener('message', (event) => receive(event.data));
      worker.addEventListener('error', (event) => this.stop(new Error(`pwmesh worker: ${event.message || 'error'}`)));
    }
  }

  // A worker that died or was terminated fails every call still waiting for it, and every later one.
  stop(error) {
    this.dead ??= error;
    for (const call of this.pending.values()) call.reject(this.dead);
    this.pending.clear();
  }

  // A request that makes a mesh or an asset: its reply's `handle`, or none.
  // Counted before the reply, so that handles opened at once spread over a pool.
  async make(op, args, transfer = []) {
    ++this.handles;
    try {
      const reply = await this.call(op, args, transfer);
      if (!reply.handle) --this.handles;
      return reply;
    } catch (error) {
      --this.handles;
      throw error;
    }
  }

  release(handle) {
    --this.handles;
    this.call('destroy', { handle }).catch(() => {});  // a dead worker has freed it already
  }

  call(op, args = {}, transfer = []) {
    if (this.dead) return Promise.reject(this.dead);
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ id, op, ...args }, transfer);
    });
  }
}

class WorkerDecoder {
  constructor(connections) {
    this.connections = connections;
  }

  // The worker with the fewest open meshes and assets.
  leastLoaded() {
    return this.connections.reduce((best, c) => (c.handles < best.handles ? c : best));
  }

  async openExtension(extension, { quantized = false } = {}) {
    const connection = this.leastLoaded();
    const reply = await connection.make('openExtension', { extension: extensionJson(extension), quantized });
    return { status: reply.status, mesh: reply.handle ? new WorkerMesh(connection, reply.handle, reply.levels) : null };
  }

  async openAsset(bytes, { quantized = false } = {}) {
    const connection = this.leastLoaded();
    const copy = copyOf(bytes);
    const reply = await connection.make('openAsset', { bytes: copy, quantized }, [copy.buffer]);
    return { status: reply.status, asset: reply.handle ? new WorkerAsset(connection, reply.handle, reply.primitives) : null };
  }

  terminate() {
    for (const c of this.connections) {
      c.worker.terminate();
      c.stop(new Error('pwmesh worker: terminated'));
    }
  }
}

// A handle in a worker: Handle's live() and destroy(), which frees it there.
class WorkerHandle extends Handle {
  constructor(connection, handle, kind) {
    super(connection, handle, kind, (h) => connection.release(h));
  }

  get connection() { return this.decoder; }  // Handle's owner: here the worker's connection
}

/** A .glb opened in a worker (see createWorkerDecoder); its meshes decode in the same worker. */
class WorkerAsset extends WorkerHandle {
  constructor(connection, handle, primitives) {
    super(connection, handle, 'asset');
    this.list = primitives;
  }

  primitives() { return this.list; }

  async createMesh(index) {
    const reply = await this.connection.make('createMesh', { asset: this.live(), index });
    return { status: reply.status, mesh: reply.handle ? new WorkerMesh(this.connection, reply.handle, reply.levels) : null };
  }
}

/** One progressive primitive decoded in a worker (see createWorkerDecoder). */
class WorkerMesh extends WorkerHandle {
  constructor(connection, handle, levels) {
    super(connection, handle, 'mesh');
    this.levels = levels;
    this.decodedLevels = 0;
    this.lastUpdate = null;
  }

  get levelCount() { return this.levels.length; }
  level(k) { return this.levels[k] || null; }

  async decodeNext(bytes) {
    const copy = copyOf(bytes);
    return this.settle(await this.connection.call('decodeNext', { mesh: this.live(), bytes: copy }, [copy.buffer]));
  }

  async decodeTo(level) {
    return this.settle(await this.connection.call('decodeTo', { mesh: this.live(), level }));
  }

  // A decode call's reply: keeps its level count and slices, returns its status.
  settle(reply) {
    this.decodedLevels = reply.decodedLevels;
    this.lastUpdate = reply.update;
    return reply.status;
  }

  update() { return this.lastUpdate; }

  async levelForError(maxError) {
    return (await this.connection.call('levelForError', { mesh: this.live(), maxError })).level;
  }

  /** Which worker of the pool decodes this mesh (its index in createWorkerDecoder's array). */
  get worker() { return this.connection.index; }
}
