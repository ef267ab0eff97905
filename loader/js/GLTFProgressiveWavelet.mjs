// EXT_mesh_progressive_wavelet for three.js's GLTFLoader: the scene arrives
// with every progressive primitive at its decoded base level, then refines
// level by level, a few milliseconds of each frame, uploading each level's new
// (or moved) vertices and the index buffer from its first rewritten triangle on.
//
//   import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
//   import { createDecoder } from './pwmesh_loader.mjs';
//   import { GLTFProgressiveWavelet } from './GLTFProgressiveWavelet.mjs';
//
//   const decoder = await createDecoder(fetch('pwmesh_loader.wasm'));
//   const loader = new GLTFLoader().register((parser) => new GLTFProgressiveWavelet(parser, { decoder }));
//   const gltf = await loader.loadAsync('model.glb');   // base levels decoded
//   scene.add(gltf.scene);
//   await gltf.userData.progressiveWavelet.refined;     // every level decoded
//
// `decoder` is createDecoder's, which decodes on this thread, or
// createWorkerDecoder's, which decodes in a worker: this thread then only
// copies each level's slices into the buffers.
//
// Options: `maxError` stops at the coarsest level within that error (the
// extension's `error`, in mesh units); `onLevel(info)` is called after each
// level with { mesh, primitive, level, levelCount, vertexCount, triangleCount };
// `nextFrame()` returns a promise that resolves when the next levels may be
// decoded (by default the next animation frame, or a macrotask in Node);
// `frameBudgetMs` (default 4) is how long each frame may go on decoding: every
// primitive still refining gets a level, and then more while the budget lasts
// (0: one level per frame). The coarse levels are small, so most go in the first frames.
//
// Each level's bytes come from parser.getDependency('bufferView'), so a file
// converted with --split-levels fetches a level's buffer only when it is due.
// A level that fails to decode stops that primitive at its last good level,
// with a console warning: the fallback or the decoded mesh is never mixed.
import { Box3, BufferAttribute, Sphere, Vector3 } from 'three';

const EXTENSION = 'EXT_mesh_progressive_wavelet';

// glTF attribute semantics to three.js attribute names (as GLTFLoader names them).
const ATTRIBUTE_NAMES = {
  POSITION: 'position', NORMAL: 'normal', TANGENT: 'tangent', COLOR_0: 'color',
  TEXCOORD_0: 'uv', TEXCOORD_1: 'uv1', TEXCOORD_2: 'uv2', TEXCOORD_3: 'uv3',
  JOINTS_0: 'skinIndex', WEIGHTS_0: 'skinWeight',
};

function defaultNextFrame() {
  if (typeof requestAnimationFrame === 'function') return new Promise((resolve) => requestAnimationFrame(() => resolve()));
  return new Promise((resolve) => setTimeout(resolve, 0));
}

export class GLTFProgressiveWavelet {
  constructor(parser, { decoder, maxError = 0, onLevel = null, nextFrame = defaultNextFrame, frameBudgetMs = 4 } = {}) {
    if (!decoder) throw new Error(`${EXTENSION}: the plugin needs a decoder (createDecoder from pwmesh_loader.mjs)`);
    this.name = EXTENSION;
    this.parser = parser;
    this.decoder = decoder;
    this.maxError = maxError;
    this.onLevel = onLevel;
    this.nextFrame = nextFrame;
    this.frameBudgetMs = frameBudgetMs;
  }

  async afterRoot(result) {
    const json = this.parser.json;
    // The scene's meshes by glTF primitive; meshes that reuse a primitive share its geometry.
    const primitives = new Map();
    for (const [object, ref] of this.parser.associations) {
      if (!object.isMesh || ref.meshes === undefined || ref.primitives === undefined) continue;
      const definition = json.meshes[ref.meshes].primitives[ref.primitives];
      const extension = definition.extensions && definition.extensions[EXTENSION];
      if (!extension) continue;
      if (Object.keys(object.geometry.morphAttributes).length) continue;  // morph targets follow the fallback's vertices
      const key = `${ref.meshes}/${ref.primitives}`;
      if (!primitives.has(key))
        primitives.set(key, { mesh: ref.meshes, primitive: ref.primitives, extension, definition, geometries: new Set() });
      primitives.get(key).geometries.add(object.geometry);
    }

    // Level 0 before the scene is handed over, so that the decoded base
    // replaces the fallback before anything is drawn; every primitive's at
    // once, so that a pool of workers decodes them in parallel.
    const opened = await Promise.all([...primitives.values()].map(async (p) => {
      const stream = new PrimitiveStream(this, p);
      return (await stream.open()) ? stream : null;
    }));
    const streams = opened.filter((stream) => stream !== null);
    const refined = (async () => {
      let refining = streams;
      while (refining.length) {
        await this.nextFrame();
        const start = performance.now();
        do {
          // Every refining primitive's next level at once: a worker decoder queues them.
          const going = await Promise.all(refining.map((stream) => stream.step()));
          refining = refining.filter((_, i) => going[i]);
        } while (refining.length && performance.now() - start < this.frameBudgetMs);
      }
      for (const stream of streams) stream.close();
    })();
    // What a caller can watch: each primitive's progress, and when refinement ends.
    result.userData.progressiveWavelet = { refined, primitives: streams.map((s) => s.progress) };
  }
}

// One progressive primitive: its decoder, and the three.js buffers it fills.
// The buffers are allocated once, at the size of the last level to decode, and drawn up to the
// current level (drawRange), so a level uploads only the vertices it appended
// or moved, and the index buffer from its lowest rewritten triangle on (addUpdateRange).
class PrimitiveStream {
  constructor(plugin, p) {
    this.plugin = plugin;
    this.p = p;
    this.mesh = null;
    this.last = 0;
    this.attributes = [];  // { name, itemSize, attribute }: POSITION, then the mesh's attributes in order
    this.index = null;
    this.progress = { mesh: p.mesh, primitive: p.primitive, levelCount: p.extension.levels.length, decodedLevels: 0 };
  }

  warn(what) {
    console.warn(`${EXTENSION}: mesh ${this.p.mesh} primitive ${this.p.primitive}: ${what}`);
  }

  async open() {
    const { status, mesh } = await this.plugin.decoder.openExtension(this.p.extension);
    if (!status.ok) {
      this.warn(`${status.name}: ${status.message}; keeping the fallback`);
      return false;
    }
    this.mesh = mesh;
    const levels = this.p.extension.levels;
    this.last = levels.length - 1;
    if (this.plugin.maxError > 0) this.last = await mesh.levelForError(this.plugin.maxError);
    if ((await this.decodeLevel()) === 'failed') {
      this.close();
      return false;
    }
    return true;
  }

  // Decodes the next level; false when the primitive is done (or failed).
  async step() {
    if (!this.mesh || this.mesh.decodedLevels > this.last) return false;
    return (await this.decodeLevel()) === 'more';
  }

  // 'more' or 'done' when the next level decoded, 'failed' when it did not.
  async decodeLevel() {
    const k = this.mesh.decodedLevels;
    const level = this.p.extension.levels[k];
    let bytes;
    try {
      bytes = await this.plugin.parser.getDependency('bufferView', level.bufferView);
    } catch (error) {
      this.warn(`level ${k}: its bytes could not be loaded (${error.message || error})`);
      return 'failed';
    }
    const status = await this.mesh.decodeNext(bytes);
    if (!status.ok) {
      this.warn(`level ${k}: ${status.name}: ${status.message}; ${k > 0 ? `staying at level ${k - 1}` : 'keeping the fallback'}`);
      return 'failed';
    }
    const update = this.mesh.update();
    this.upload(update, k === 0);
    this.progress.decodedLevels = k + 1;
    if (this.plugin.onLevel)
      this.plugin.onLevel({
        mesh: this.p.mesh, primitive: this.p.primitive, level: k, levelCount: this.p.extension.levels.length,
        vertexCount: update.vertexCount, triangleCount: update.triangleCount,
      });
    return this.mesh.decodedLevels <= this.last ? 'more' : 'done';
  }

  // Copies the level's slices (ProgressiveMesh.update) into the three.js buffers.
  upload(update, first) {
    if (first) this.allocate(update, this.p.extension.levels[this.last]);
    // The new vertices, in every attribute: this.attributes follows update.vertices.attributes.
    const { first: from, count } = update.vertices;
    if (count > 0)
      this.attributes.forEach(({ itemSize, attribute }, i) => patch(attribute, update.vertices.attributes[i].data, from * itemSize));
    // Moved vertices (lifted levels): their positions only, as one range.
    if (update.moved) patch(this.attributes[0].attribute, update.moved.data, 3 * update.moved.first);
    // Triangles, from the lowest rewritten one on.
    patch(this.index, update.indices.data, 3 * update.indices.first);

    // The bounds of the decoded vertices: three.js would otherwise compute
    // them over the whole buffers, whose undecoded tail is zeros.
    const { bounds } = update;
    const box = bounds ? new Box3(new Vector3().fromArray(bounds.min), new Vector3().fromArray(bounds.max)) : new Box3();
    const sphere = bounds ? new Sphere(new Vector3().fromArray(bounds.center), bounds.radius) : new Sphere();
    for (const geometry of this.p.geometries) {
      geometry.setDrawRange(0, 3 * update.triangleCount);
      geometry.boundingBox = box.clone();
      geometry.boundingSphere = sphere.clone();
    }
  }

  // The buffers, at the size of the last level to decode, replacing the fallback's.
  allocate(update, final) {
    const geometries = [...this.p.geometries];
    this.attributes = update.vertices.attributes.map(({ name, components: itemSize }) => ({
      name: ATTRIBUTE_NAMES[name] || name, itemSize, attribute: new BufferAttribute(new Float32Array(final.vertexCount * itemSize), itemSize),
    }));
    this.index = new BufferAttribute(new Uint32Array(3 * final.triangleCount), 1);
    for (const geometry of geometries) {
      for (const a of this.attributes) geometry.setAttribute(a.name, a.attribute);
      geometry.setIndex(this.index);
      geometry.clearGroups();
    }
  }

  close() {
    if (this.mesh) this.mesh.destroy();
    this.mesh = null;
  }
}

// Copies `data` into `attribute` from element `offset` on, and marks that range for upload.
function patch(attribute, data, offset) {
  attribute.array.set(data, offset);
  attribute.addUpdateRange(offset, data.length);
  attribute.needsUpdate = true;
}
