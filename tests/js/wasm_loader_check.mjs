#!/usr/bin/env node
// Drives the WebAssembly loader (loader/js/pwmesh_loader.mjs) and the three.js
// plugin (loader/js/GLTFProgressiveWavelet.mjs) over one converted .glb, for
// tests/wasm_loader_test.cpp, which compares what it prints with the native
// loader's output.
//
//   node tests/js/wasm_loader_check.mjs WASM FILE.glb WORKDIR [MAX_ERROR]
//
// Prints one JSON object (its last line of output):
//   levels:  per level of the first primitive, decoded directly:
//            { status, vertexCount, triangleCount, positions, indices, attributes: { NAME: hash } }
//            (hashes are FNV-1a 32 over the bytes)
//   hostile: statuses of bad input (garbage JSON, a truncated and a corrupted level)
//   three:   the plugin: the levels it reported, the geometry when the scene was
//            handed over (base) and after refinement (final), the files fetched by
//            then, and the update ranges each level left for the renderer (uploads)
//            (one level per frame: frameBudgetMs 0)
//   threeWorker: the same, with the decoder in a worker (createWorkerDecoder)
//   threeBudget: the plugin with a frame budget no level outlasts: the frames
//            it took, and its final geometry
//   worker:  statuses of bad input through the worker, and its level updates'
//            hashes against those of the decoder on this thread; a pool of two
//            workers decoding two meshes at once
//   firstDecodeMs, warmDecodeMs: the direct decode of every level, first and best of five
//
// The plugin imports 'three' by name, as three.js addons do: WORKDIR gets a
// copy of loader/js/ and a node_modules link to tools/node/node_modules.
import { copyFileSync, mkdirSync, readFileSync, rmSync, symlinkSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const [wasmFile, glbFile, workDir, maxErrorArg] = process.argv.slice(2);
if (!workDir) {
  console.error('usage: node tests/js/wasm_loader_check.mjs WASM FILE.glb WORKDIR [MAX_ERROR]');
  process.exit(2);
}
const source = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
mkdirSync(workDir, { recursive: true });
for (const f of ['pwmesh_loader.mjs', 'pwmesh_worker.mjs', 'GLTFProgressiveWavelet.mjs']) copyFileSync(path.join(source, 'loader/js', f), path.join(workDir, f));
rmSync(path.join(workDir, 'node_modules'), { force: true });
symlinkSync(path.join(source, 'tools/node/node_modules'), path.join(workDir, 'node_modules'));

const at = (f) => pathToFileURL(path.join(workDir, f)).href;
const { createDecoder, createWorkerDecoder } = await import(at('pwmesh_loader.mjs'));
const { Worker } = await import('node:worker_threads');
const newWorker = () => new Worker(new URL(at('pwmesh_worker.mjs')));
const startWorker = (count = 1) => createWorkerDecoder(count === 1 ? newWorker() : Array.from({ length: count }, newWorker), readFileSync(wasmFile));
const { GLTFProgressiveWavelet } = await import(at('GLTFProgressiveWavelet.mjs'));
const three = await import(at('node_modules/three/build/three.module.js'));
const { GLTFLoader } = await import(at('node_modules/three/examples/jsm/loaders/GLTFLoader.js'));
const { fileLoadingManager, installBrowserGlobals } = await import(pathToFileURL(path.join(source, 'scripts/three_in_node.mjs')).href);
installBrowserGlobals();

function fnv(array) {
  const bytes = array ? new Uint8Array(array.buffer, array.byteOffset, array.byteLength) : new Uint8Array(0);
  let h = 0x811c9dc5;
  for (let i = 0; i < bytes.length; ++i) h = Math.imul(h ^ bytes[i], 0x01000193) >>> 0;
  return h;
}

const decoder = await createDecoder(readFileSync(wasmFile));
const glb = readFileSync(glbFile);
const out = { levels: [], hostile: {}, three: {} };

// The first progressive primitive's extension object, and each level's bytes
// (for levels inside the .glb), given its entry of Asset.primitives().
function extensionOf(primitive) {
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + glb.readUInt32LE(12))));
  return {
    extension: json.meshes[primitive.mesh].primitives[primitive.primitive].extensions.EXT_mesh_progressive_wavelet,
    levelBytes: (k) => glb.subarray(primitive.levels[k].byteOffset, primitive.levels[k].byteOffset + primitive.levels[k].byteLength),
  };
}

// Every level, decoded directly from the asset's bytes.
{
  const { status, asset } = decoder.openAsset(glb);
  if (!status.ok) throw new Error(`openAsset: ${status.name}: ${status.message}`);
  const primitive = asset.primitives()[0];
  out.primitives = asset.primitives().length;
  out.levelCount = primitive.levels.length;
  const { mesh } = asset.createMesh(0);
  for (let k = 0; k < primitive.levels.length; ++k) {
    const s = mesh.decodeTo(k);
    const v = mesh.view();
    const attributes = {};
    for (const a of v.attributes) attributes[a.name] = fnv(a.data);
    out.levels.push({ status: s.name, vertexCount: v.vertexCount, triangleCount: v.triangleCount, positions: fnv(v.positions), indices: fnv(v.indices), attributes });
  }
  mesh.destroy();
  const times = [];
  for (let r = 0; r < 6; ++r) {
    const { mesh: m } = asset.createMesh(0);
    const t0 = performance.now();
    m.decodeTo(primitive.levels.length - 1);
    times.push(performance.now() - t0);
    m.destroy();
  }
  // The last level again, as the codec's integers (when every level is inside the .glb).
  if (primitive.levels.every((l) => l.uri === '')) {
    const q = decoder.openAsset(glb, { quantized: true }).asset;
    const { mesh: qm } = q.createMesh(0);
    const status = qm.decodeTo(primitive.levels.length - 1);
    const v = qm.view();
    const describe = (x) => ({ hash: fnv(x.data), componentType: x.componentType, components: x.components, stride: x.stride,
                               encoding: x.encoding, bits: x.bits, offset: x.offset, scale: x.scale });
    const attributes = {};
    for (const a of v.attributes) attributes[a.name] = describe(a.quantized);
    out.quantized = { status: status.name, floatsNull: v.positions === null && v.attributes.every((a) => a.data === null),
                      positions: describe(v.quantizedPositions), attributes };
    qm.destroy();
    q.destroy();
  }
  out.firstDecodeMs = times[0];
  out.warmDecodeMs = Math.min(...times.slice(1));

  // Bad input (with a level 1 to spoil): errors come back as statuses, and the last good level stays.
  if (primitive.levels.length >= 2) {
    const { extension, levelBytes } = extensionOf(primitive);
    out.hostile.garbageJson = decoder.openExtension('{"levels": [').status.name;
    const opened = decoder.openExtension(extension);
    const m = opened.mesh;
    out.hostile.level0 = m.decodeNext(levelBytes(0)).name;
    const base = fnv(m.view().positions);
    out.hostile.truncated = m.decodeNext(levelBytes(1).subarray(0, levelBytes(1).length - 1)).name;
    const corrupt = Uint8Array.from(levelBytes(1));
    for (let i = 0; i < corrupt.length; ++i) corrupt[i] ^= 0x5a;
    out.hostile.corrupted = m.decodeNext(corrupt).name;
    out.hostile.levelsAfterBadBytes = m.decodedLevels;
    out.hostile.baseKept = fnv(m.view().positions) === base;
    out.hostile.goodAfterBad = m.decodeNext(levelBytes(1)).name;
    m.destroy();
    try {
      m.view();
      out.hostile.destroyedUse = 'no error';
    } catch (e) {
      out.hostile.destroyedUse = e.message;
    }
    asset.destroy();

    // Mutated levels (1 to 4 bytes changed, deterministic): each decode returns
    // a status, never throws, and a failed level leaves the mesh as it was.
    let seed = 0x2545f491;
    const random = (n) => {
      seed ^= seed << 13; seed >>>= 0; seed ^= seed >>> 17; seed ^= seed << 5; seed >>>= 0;
      return seed % n;
    };
    const mutations = { statuses: {}, threw: 0, advancedOnFailure: 0 };
    for (let i = 0; i < 300; ++i) {
      const k = random(primitive.levels.length);
      const bytes = Uint8Array.from(levelBytes(k));
      for (let j = 1 + random(4); j > 0; --j) bytes[random(bytes.length)] ^= 1 + random(255);
      const { mesh: victim } = decoder.openExtension(extension);
      try {
        for (let good = 0; good < k; ++good) victim.decodeNext(levelBytes(good));
        const s = victim.decodeNext(bytes);
        mutations.statuses[s.name] = (mutations.statuses[s.name] || 0) + 1;
        if (!s.ok && victim.decodedLevels !== k) ++mutations.advancedOnFailure;
      } catch (e) {
        ++mutations.threw;
        mutations.error ??= e.message;
      }
      victim.destroy();
    }
    out.hostile.mutations = mutations;

  }

  // Limits: a stream that declares more than the decoder allows is refused before it is allocated.
  const small = await createDecoder(readFileSync(wasmFile), { maxVertices: out.levels[0].vertexCount });
  const capped = small.openAsset(glb);
  if (capped.asset) {
    const { status: created, mesh: cappedMesh } = capped.asset.createMesh(0);
    out.hostile.overLimit = cappedMesh ? cappedMesh.decodeTo(primitive.levels.length - 1).name : created.name;
    if (cappedMesh) cappedMesh.destroy();
    capped.asset.destroy();
  } else {
    out.hostile.overLimit = capped.status.name;
  }
}

// The decoder in a worker, level by level from the extension, against the
// decoder on this thread: the same statuses and the same slices (hashed).
const opened = decoder.openAsset(glb).asset;
const primitive = opened.primitives()[0];
opened.destroy();
if (primitive.levels.length >= 2 && primitive.levels.every((l) => l.uri === '')) {
  const { extension, levelBytes } = extensionOf(primitive);
  const hashUpdate = (u) => u && {
    vertexCount: u.vertexCount, triangleCount: u.triangleCount, first: u.vertices.first, count: u.vertices.count,
    attributes: u.vertices.attributes.map((a) => [a.name, a.components, fnv(a.data)]),
    moved: u.moved && [u.moved.first, u.moved.count, fnv(u.moved.data)], indices: [u.indices.first, fnv(u.indices.data)], bounds: u.bounds,
  };
  const remote = await startWorker();
  const w = {};
  w.garbageJson = (await remote.openExtension('{"levels": [')).status.name;
  const { mesh: far } = await remote.openExtension(extension);
  const { mesh: near } = decoder.openExtension(extension);
  w.levelCount = far.levelCount;
  w.levelsMatch = far.levels.every((l, k) => JSON.stringify(l) === JSON.stringify(near.level(k)));
  w.level0 = (await far.decodeNext(levelBytes(0))).name;
  near.decodeNext(levelBytes(0));
  const corrupt = Uint8Array.from(levelBytes(1));
  for (let i = 0; i < corrupt.length; ++i) corrupt[i] ^= 0x5a;
  w.corrupted = (await far.decodeNext(corrupt)).name;
  w.updateAfterBadBytes = far.update();
  w.levelsAfterBadBytes = far.decodedLevels;
  w.corruptCopyKept = corrupt[0] === (levelBytes(1)[0] ^ 0x5a);
  let same = 0;
  for (let k = 1; k < primitive.levels.length; ++k) {
    const status = await far.decodeNext(levelBytes(k));
    near.decodeNext(levelBytes(k));
    if (status.ok && JSON.stringify(hashUpdate(far.update())) === JSON.stringify(hashUpdate(near.update()))) ++same;
  }
  w.levelsWithTheSameUpdate = same;
  w.decodedLevels = far.decodedLevels;
  far.destroy();
  near.destroy();
  try {
    await far.decodeNext(levelBytes(0));
    w.destroyedUse = 'no error';
  } catch (e) {
    w.destroyedUse = e.message;
  }
  // A whole .glb through the worker: the same primitives, and decodeTo's last
  // level the same as on this thread; bad bytes the same status.
  const farAsset = (await remote.openAsset(glb)).asset;
  const nearAsset = decoder.openAsset(glb).asset;
  w.assetPrimitivesMatch = JSON.stringify(farAsset.primitives()) === JSON.stringify(nearAsset.primitives());
  const { mesh: farWhole } = await farAsset.createMesh(0);
  const { mesh: nearWhole } = nearAsset.createMesh(0);
  w.decodeTo = (await farWhole.decodeTo(primitive.levels.length - 1)).name;
  nearWhole.decodeTo(primitive.levels.length - 1);
  w.decodeToMatches = JSON.stringify(hashUpdate(farWhole.update())) === JSON.stringify(hashUpdate(nearWhole.update()));
  w.decodedLevelsAfterDecodeTo = farWhole.decodedLevels;
  [farWhole, nearWhole, farAsset, nearAsset].forEach((h) => h.destroy());
  const garbage = new Uint8Array([0x67, 0x6c, 0x54, 0x46, 2, 0, 0, 0, 9, 9, 9, 9]);
  w.garbageAsset = (await remote.openAsset(garbage)).status.name;
  w.garbageAssetHere = decoder.openAsset(garbage).status.name;
  remote.terminate();
  // Calls on a terminated decoder, and on a worker that dies before it answers, reject.
  w.afterTerminate = await remote.openExtension(extension).then(() => 'resolved', (e) => e.message);
  w.deadWorker = await createWorkerDecoder(new Worker('process.exit(3)', { eval: true }), readFileSync(wasmFile))
    .then(() => 'resolved', (e) => e.message);

  // A pool of two: two meshes opened at once go to different workers, decode
  // concurrently, and end with the main thread decoder's last level.
  const pool = await startWorker(2);
  const pair = (await Promise.all([pool.openExtension(extension), pool.openExtension(extension)])).map((r) => r.mesh);
  w.poolWorkers = pair.map((m) => m.worker);
  await Promise.all(pair.map(async (m) => {
    for (let k = 0; k < primitive.levels.length; ++k) await m.decodeNext(levelBytes(k));
  }));
  const { mesh: reference } = decoder.openExtension(extension);
  for (let k = 0; k < primitive.levels.length; ++k) reference.decodeNext(levelBytes(k));
  const last = JSON.stringify(hashUpdate(reference.update()));
  w.poolLastLevelsMatch = pair.map((m) => JSON.stringify(hashUpdate(m.update())) === last);
  reference.destroy();
  pair.forEach((m) => m.destroy());
  pool.terminate();
  out.worker = w;
}

// The three.js plugin. External buffers are handed over as data: URIs (Node's
// fetch reads no files), and each one fetched is recorded.
async function runPlugin(decoder, frameBudgetMs = 0) {
  const result = { frames: 0 };
  const fetched = [];
  const manager = fileLoadingManager(three, glbFile, (url) => fetched.push(url));
  const reported = [];
  // Where a renderer would upload: before each refinement step, and at the
  // end. Each sample records the update ranges pending since the last one (the
  // level just decoded), then clears them, as WebGLRenderer does.
  let target = null;
  const uploads = [];
  const sampleUploads = () => {
    if (!target) return;
    const g = target.geometry;
    const ranges = (a) => ({ ranges: a.updateRanges.length, elements: a.updateRanges.reduce((n, r) => n + r.count, 0) });
    uploads.push({ level: reported[reported.length - 1], index: ranges(g.index), position: ranges(g.getAttribute('position')) });
    g.index.clearUpdateRanges();
    g.getAttribute('position').clearUpdateRanges();
  };
  const loader = new GLTFLoader(manager).register((parser) => new GLTFProgressiveWavelet(parser, {
    decoder,
    maxError: maxErrorArg ? Number(maxErrorArg) : 0,
    onLevel: (info) => reported.push(info.level),
    frameBudgetMs,
    nextFrame: () => new Promise((resolve) => setTimeout(resolve, 0)).then(() => {
      ++result.frames;
      sampleUploads();
    }),
  }));
  const data = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength);
  // The plugin's warnings; Node cannot decode the textures, which GLTFLoader reports too.
  const warnings = [];
  const original = { warn: console.warn, error: console.error };
  console.warn = console.error = (...args) => {
    const text = args.map(String).join(' ');
    if (text.includes('EXT_mesh_progressive_wavelet')) warnings.push(text);
  };
  const gltf = await new Promise((resolve, reject) => loader.parse(data, '', resolve, reject));
  gltf.scene.traverse((object) => { if (object.isMesh && !target) target = object; });
  // The drawn part of the geometry; its vertices are those of the level last reported.
  const state = () => {
    const g = target.geometry;
    const triangles = g.drawRange.count === Infinity ? g.index.count / 3 : g.drawRange.count / 3;
    const indices = g.index.array.subarray(0, 3 * triangles);
    const vertexCount = reported.length ? out.levels[reported[reported.length - 1]].vertexCount : 0;
    return {
      level: reported.length ? reported[reported.length - 1] : -1,
      triangleCount: triangles,
      positions: fnv(g.getAttribute('position').array.subarray(0, 3 * vertexCount)),
      indices: fnv(indices),
      attributes: Object.keys(g.attributes).sort(),
      sphereRadius: g.boundingSphere ? g.boundingSphere.radius : null,
      fetched: fetched.length,
      decodedLevels: gltf.userData.progressiveWavelet.primitives[0].decodedLevels,
    };
  };
  result.base = state();
  result.reportedAtBase = reported.length;
  await gltf.userData.progressiveWavelet.refined;
  sampleUploads();
  result.uploads = uploads;
  result.final = state();
  result.reported = reported;
  result.warnings = warnings;
  Object.assign(console, original);
  return result;
}
out.three = await runPlugin(decoder);
out.threeBudget = await runPlugin(decoder, 1e9);
const remote = await startWorker(2);
out.threeWorker = await runPlugin(remote);
remote.terminate();

console.log(JSON.stringify(out));
