// The WebAssembly loader in a worker, so that decoding never blocks the thread
// that draws. The page talks to it through createWorkerDecoder in
// pwmesh_loader.mjs, which documents the calls; this file only answers them.
//
//   const worker = new Worker(new URL('./pwmesh_worker.mjs', import.meta.url), { type: 'module' });
//   const decoder = await createWorkerDecoder(worker, fetch('pwmesh_loader.wasm'));
//
// In Node, the same file runs under node:worker_threads.
//
// Each request is { id, op, ...arguments } and gets one reply { id, ...result },
// or { id, error } when the call threw (misuse, or a module that aborted).
// Decoded levels come back as copies whose buffers are transferred, not cloned.
import { createDecoder } from './pwmesh_loader.mjs';

const port = typeof self === 'object' && typeof self.postMessage === 'function' ? self : (await import('node:worker_threads')).parentPort;

let decoder = null;
const handles = new Map();  // id -> Asset or ProgressiveMesh (their `kind` says which)
let nextHandle = 1;

function keep(handle) {
  const id = nextHandle++;
  handles.set(id, handle);
  return id;
}

function handleOf(id, kind) {
  const handle = handles.get(id);
  if (!handle || handle.kind !== kind) throw new Error(`no ${kind} ${id} in this worker`);
  return handle;
}
const meshOf = (id) => handleOf(id, 'mesh');

function initialized() {
  if (!decoder) throw new Error('the worker decoder was not initialized');
  return decoder;
}

// A new mesh's handle and level table, for the reply that hands it over.
function adoptMesh(status, mesh) {
  if (!mesh) return { status };
  const levels = [];
  for (let k = 0; k < mesh.levelCount; ++k) levels.push(mesh.level(k));
  return { status, handle: keep(mesh), levels };
}

// A decode call's reply: its status, and the slices it changed (copies, to transfer).
function decoded(mesh, status) {
  return { status, decodedLevels: mesh.decodedLevels, update: status.ok ? mesh.update({ copy: true }) : null };
}

const operations = {
  async init({ module, limits }) {
    decoder = await createDecoder(module, limits);
    return {};
  },
  openExtension({ extension, quantized }) {
    const { status, mesh } = initialized().openExtension(extension, { quantized });
    return adoptMesh(status, mesh);
  },
  openAsset({ bytes, quantized }) {
    const { status, asset } = initialized().openAsset(bytes, { quantized });
    if (!asset) return { status };
    return { status, handle: keep(asset), primitives: asset.primitives() };
  },
  createMesh({ asset, index }) {
    const { status, mesh } = handleOf(asset, 'asset').createMesh(index);
    return adoptMesh(status, mesh);
  },
  decodeNext({ mesh, bytes }) {
    const m = meshOf(mesh);
    return decoded(m, m.decodeNext(bytes));
  },
  decodeTo({ mesh, level }) {
    const m = meshOf(mesh);
    return decoded(m, m.decodeTo(level));
  },
  levelForError({ mesh, maxError }) {
    return { level: meshOf(mesh).levelForError(maxError) };
  },
  destroy({ handle }) {
    const h = handles.get(handle);
    if (!h) throw new Error(`no handle ${handle} in this worker`);
    h.destroy();
    handles.delete(handle);
    return {};
  },
};

// The buffers of a level update's slices: each is its own copy, so all can move.
function transferables(update) {
  if (!update) return [];
  const arrays = [...update.vertices.attributes.map((a) => a.data), update.indices.data];
  if (update.moved) arrays.push(update.moved.data);
  return arrays.map((a) => a.buffer);
}

async function answer(request) {
  let reply;
  try {
    const operation = operations[request.op];
    if (!operation) throw new Error(`unknown request '${request.op}'`);
    reply = await operation(request);
  } catch (error) {
    reply = { error: String((error && error.message) || error) };
  }
  reply.id = request.id;
  port.postMessage(reply, transferables(reply.update));
}

if (typeof port.on === 'function') port.on('message', answer);
else port.addEventListener('message', (event) => answer(event.data));
