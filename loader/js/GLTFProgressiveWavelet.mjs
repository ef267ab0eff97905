// EXT_mesh_progressive_wavelet for three.js's GLTFLoader: the scene arrives
// with every progressive primitive at its decoded base level, then refines
// level by level, one level per frame, uploading each level's new (or moved)
// vertices and the index buffer from its first rewritten triangle on.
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
// Options: `maxError` stops at the coarsest level within that error (the
// extension's `error`, in mesh units); `onLevel(info)` is called after each
// level with { mesh, primitive, level, levelCount, vertexCount, triangleCount };
// `nextFrame()` returns a promise that resolves when the next level may be
// decoded (by default the next animation frame, or a macrotask in Node).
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
  constructor(parser, { decoder, maxError = 0, onLevel = null, nextFrame = defaultNextFrame } = {}) {
    if (!decoder) throw new Error(`${EXTENSION}: the plugin needs a decoder (createDecoder from pwmesh_loader.mjs)`);
    this.name = EXTENSION;
    this.parser = parser;
    this.decoder = decoder;
    this.maxError = maxError;
    this.onLevel = onLevel;
    this.nextFrame = nextFrame;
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
    // replaces the fallback before anything is drawn.
    const streams = [];
    for (const p of primitives.values()) {
      const stream = new PrimitiveStream(this, p);
      if (await stream.open()) streams.push(stream);
    }
    const refined = (async () => {
      for (let more = true; more;) {
        more = false;
        await this.nextFrame();
        for (const stream of streams) more = (await stream.step()) || more;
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
    this.attributes = [];  // { name, itemSize, attribute }: POSITION, then the view's attributes in order
    this.index = null;
    this.progress = { mesh: p.mesh, primitive: p.primitive, levelCount: p.extension.levels.length, decodedLevels: 0 };
  }

  warn(what) {
    console.warn(`${EXTENSION}: mesh ${this.p.mesh} primitive ${this.p.primitive}: ${what}`);
  }

  async open() {
    const { status, mesh } = this.plugin.decoder.openExtension(this.p.extension);
    if (!status.ok) {
      this.warn(`${status.name}: ${status.message}; keeping the fallback`);
      return false;
    }
    this.mesh = mesh;
    const levels = this.p.extension.levels;
    this.last = levels.length - 1;
    if (this.plugin.maxError > 0) this.last = mesh.levelForError(this.plugin.maxError);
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
    const status = this.mesh.decodeNext(bytes);
    if (!status.ok) {
      this.warn(`level ${k}: ${status.name}: ${status.message}; ${k > 0 ? `staying at level ${k - 1}` : 'keeping the fallback'}`);
      return 'failed';
    }
    const view = this.upload(k === 0);
    this.progress.decodedLevels = k + 1;
    if (this.plugin.onLevel)
      this.plugin.onLevel({
        mesh: this.p.mesh, primitive: this.p.primitive, level: k, levelCount: this.p.extension.levels.length,
        vertexCount: view.vertexCount, triangleCount: view.triangleCount,
      });
    return this.mesh.decodedLevels <= this.last ? 'more' : 'done';
  }

  // Copies what the level changed into the three.js buffers; returns the view.
  upload(first) {
    const view = this.mesh.view();
    const delta = this.mesh.delta();
    if (first) this.allocate(view, this.p.extension.levels[this.last]);
    // The new vertices, in every attribute: this.attributes follows [POSITION, ...view.attributes].
    const { first: from, count } = delta.appendedVertices;
    const sources = [view.positions, ...view.attributes.map((a) => a.data)];
    if (count > 0)
      this.attributes.forEach(({ itemSize, attribute }, i) => {
        attribute.array.set(sources[i].subarray(from * itemSize, (from + count) * itemSize), from * itemSize);
        attribute.addUpdateRange(from * itemSize, count * itemSize);
        attribute.needsUpdate = true;
      });
    // Moved vertices (lifted levels): their positions only. The lists are
    // ascending, and one upload range over each is far cheaper than a buffer
    // call per entry (thousands per level on large meshes).
    const position = this.attributes[0].attribute;
    const moved = delta.changedVertexList;
    for (const v of moved) position.array.set(view.positions.subarray(3 * v, 3 * v + 3), 3 * v);
    if (moved.length) {
      position.addUpdateRange(3 * moved[0], 3 * (moved[moved.length - 1] + 1 - moved[0]));
      position.needsUpdate = true;
    }
    // Triangles: the rewritten slots and the appended ones, uploaded from the lowest rewritten slot on.
    const index = this.index;
    const rewritten = delta.rewrittenTriangles;
    for (const t of rewritten) index.array.set(view.indices.subarray(3 * t, 3 * t + 3), 3 * t);
    const appended = delta.appendedTriangles;
    index.array.set(view.indices.subarray(3 * appended.first, 3 * (appended.first + appended.count)), 3 * appended.first);
    const lowest = rewritten.length ? Math.min(rewritten[0], appended.first) : appended.first;
    index.addUpdateRange(3 * lowest, 3 * (appended.first + appended.count - lowest));
    index.needsUpdate = true;

    const bounds = boundsOf(view.positions, view.vertexCount);
    for (const geometry of this.p.geometries) {
      geometry.setDrawRange(0, 3 * view.triangleCount);
      geometry.boundingBox = bounds.box.clone();
      geometry.boundingSphere = bounds.sphere.clone();
    }
    return view;
  }

  // The buffers, at the size of the last level to decode, replacing the fallback's.
  allocate(view, final) {
    const geometries = [...this.p.geometries];
    const layout = [{ name: 'position', itemSize: 3 }, ...view.attributes.map((a) => ({ name: ATTRIBUTE_NAMES[a.name] || a.name, itemSize: a.components }))];
    this.attributes = layout.map(({ name, itemSize }) => ({ name, itemSize, attribute: new BufferAttribute(new Float32Array(final.vertexCount * itemSize), itemSize) }));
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

// The box and sphere of the decoded vertices: three.js would otherwise
// compute them over the whole buffers, whose undecoded tail is zeros.
function boundsOf(positions, count) {
  const box = new Box3();
  const point = new Vector3();
  for (let v = 0; v < count; ++v) box.expandByPoint(point.fromArray(positions, 3 * v));
  const sphere = new Sphere(box.getCenter(new Vector3()), 0);
  let radius2 = 0;
  for (let v = 0; v < count; ++v) radius2 = Math.max(radius2, sphere.center.distanceToSquared(point.fromArray(positions, 3 * v)));
  sphere.radius = Math.sqrt(radius2);
  return { box, sphere };
}
