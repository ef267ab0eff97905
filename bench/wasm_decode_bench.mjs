#!/usr/bin/env node
// Decode speed in WebAssembly: pwmesh's loader (build/<dir>/wasm/pwmesh_loader.wasm,
// through loader/js/pwmesh_loader.mjs) against Google's draco3d decoder from npm
// (tools/node), on the same meshes, in the same Node process, alternating.
// scripts/wasm_report.sh prepares the files and runs it.
//
//   node bench/wasm_decode_bench.mjs PWMESH.wasm [--runs N] NAME=FILE.glb,FILE_cl7.drc,FILE_cl10.drc ...
//
// Each timed decode includes copying the positions and indices out of
// WebAssembly memory into JavaScript typed arrays, as a viewer must (three.js's
// DRACOLoader does the same for Draco). Prints Markdown, and the first decode
// of the run: V8 compiles a module's functions lazily, and optimizes them later.
//
// A second table decodes level by level, as the three.js plugin does (each
// level's slices copied into buffers of the last level's size), once on the
// main thread and once with the decoder in a worker (pwmesh_worker.mjs): the
// main thread's busy time is Node's event-loop utilization over the loop.
import { readFileSync, statSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const source = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const wasmFile = args.shift();
let runs = 15;
const models = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--runs') runs = Number(args[++i]);
  else {
    const [name, files] = args[i].split('=');
    const [glb, cl7, cl10] = files.split(',');
    models.push({ name, glb, cl7, cl10 });
  }
}
if (!wasmFile || models.length === 0) {
  console.error('usage: node bench/wasm_decode_bench.mjs PWMESH.wasm [--runs N] NAME=FILE.glb,FILE_cl7.drc,FILE_cl10.drc ...');
  process.exit(2);
}

const { createDecoder, createWorkerDecoder } = await import(pathToFileURL(path.join(source, 'loader/js/pwmesh_loader.mjs')).href);
const { Worker } = await import('node:worker_threads');
const require = createRequire(path.join(source, 'tools/node/package.json'));
const draco3d = require('draco3d');

const median = (values) => {
  const s = [...values].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

// pwmesh: every level of the first primitive, then the last level's arrays copied out.
function pwmeshDecode(decoder, asset) {
  const { mesh } = asset.createMesh(0);
  const status = mesh.decodeTo(mesh.levelCount - 1);
  if (!status.ok) throw new Error(`pwmesh: ${status.name}: ${status.message}`);
  const view = mesh.view();
  const out = { positions: view.positions.slice(), indices: view.indices.slice() };
  mesh.destroy();
  return out;
}

// Draco: as DRACOLoader decodes a mesh's positions and indices.
function dracoDecode(draco, bytes) {
  const decoder = new draco.Decoder();
  const mesh = new draco.Mesh();
  const status = decoder.DecodeArrayToMesh(bytes, bytes.byteLength, mesh);
  if (!status.ok() || mesh.ptr === 0) throw new Error(`draco: ${status.error_msg()}`);
  const triangles = mesh.num_faces();
  const indexBytes = triangles * 12;
  const indexPointer = draco._malloc(indexBytes);
  decoder.GetTrianglesUInt32Array(mesh, indexBytes, indexPointer);
  const indices = new Uint32Array(draco.HEAPF32.buffer, indexPointer, 3 * triangles).slice();
  draco._free(indexPointer);
  const attribute = decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, draco.POSITION));
  const values = mesh.num_points() * 3;
  const positionPointer = draco._malloc(values * 4);
  decoder.GetAttributeDataArrayForAllPoints(mesh, attribute, draco.DT_FLOAT32, values * 4, positionPointer);
  const positions = new Float32Array(draco.HEAPF32.buffer, positionPointer, values).slice();
  draco._free(positionPointer);
  draco.destroy(mesh);
  draco.destroy(decoder);
  return { positions, indices };
}

const time = (fn) => {
  const t0 = performance.now();
  const result = fn();
  return { ms: performance.now() - t0, result };
};

const pwmeshWasm = readFileSync(wasmFile);
const draco = await draco3d.createDecoderModule({});
const kB = (file) => (statSync(file).size / 1000).toFixed(1);
console.log(`| model | triangles | pwmesh .glb kB | Draco cl7 / cl10 kB | pwmesh ms | M tri/s | Draco cl7 ms | M tri/s | Draco cl10 ms | M tri/s | pwmesh / cl7 | pwmesh / cl10 |`);
console.log(`|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|`);
const decoder = await createDecoder(pwmeshWasm);
let cold = null;
for (const m of models) {
  const { status, asset } = decoder.openAsset(readFileSync(m.glb));
  if (!status.ok) throw new Error(`${m.glb}: ${status.name}: ${status.message}`);
  const first = time(() => pwmeshDecode(decoder, asset));
  cold ??= { name: m.name, ms: first.ms };
  const triangles = first.result.indices.length / 3;
  const cl7 = new Int8Array(readFileSync(m.cl7)), cl10 = new Int8Array(readFileSync(m.cl10));
  for (const bytes of [cl7, cl10]) {
    const d = dracoDecode(draco, bytes);
    if (d.indices.length / 3 !== triangles) throw new Error(`${m.name}: Draco decodes ${d.indices.length / 3} triangles, pwmesh ${triangles}`);
  }
  const ours = [], t7 = [], t10 = [];
  for (let r = 0; r < runs; ++r) {
    ours.push(time(() => pwmeshDecode(decoder, asset)).ms);
    t7.push(time(() => dracoDecode(draco, cl7)).ms);
    t10.push(time(() => dracoDecode(draco, cl10)).ms);
  }
  asset.destroy();
  const [a, b, c] = [median(ours), median(t7), median(t10)];
  const rate = (ms) => (triangles / ms / 1000).toFixed(2);
  console.log(`| ${m.name} | ${triangles} | ${kB(m.glb)} | ${kB(m.cl7)} / ${kB(m.cl10)} | ${a.toFixed(2)} | ${rate(a)} | ` +
              `${b.toFixed(2)} | ${rate(b)} | ${c.toFixed(2)} | ${rate(c)} | ${(b / a).toFixed(2)} | ${(c / a).toFixed(2)} |`);
}
// Level by level from the extension, as the plugin does: returns the wall
// time, the main thread's busy time and the longest level (wall), in ms.
async function levelByLevel(decoder, extension, levelBytes) {
  const { status, mesh } = await decoder.openExtension(extension);
  if (!status.ok) throw new Error(`pwmesh: ${status.name}: ${status.message}`);
  const last = mesh.level(mesh.levelCount - 1);
  const positions = new Float32Array(3 * last.vertexCount), indices = new Uint32Array(3 * last.triangleCount);
  let longest = 0;
  const elu = performance.eventLoopUtilization();
  const t0 = performance.now();
  for (let k = 0; k < mesh.levelCount; ++k) {
    const l0 = performance.now();
    const decoded = await mesh.decodeNext(levelBytes(k));
    if (!decoded.ok) throw new Error(`pwmesh: level ${k}: ${decoded.name}: ${decoded.message}`);
    const u = mesh.update();
    positions.set(u.vertices.attributes[0].data, 3 * u.vertices.first);
    if (u.moved) positions.set(u.moved.data, 3 * u.moved.first);
    indices.set(u.indices.data, 3 * u.indices.first);
    longest = Math.max(longest, performance.now() - l0);
  }
  const wall = performance.now() - t0;
  const busy = performance.eventLoopUtilization(elu).active;
  mesh.destroy();
  return { wall, busy, longest };
}

console.log(`\n| model | levels | main thread: all levels ms | longest level ms | worker: all levels ms | main thread busy ms | busy / main-thread decode |`);
console.log(`|---|--:|--:|--:|--:|--:|--:|`);
const remote = await createWorkerDecoder(new Worker(new URL(pathToFileURL(path.join(source, 'loader/js/pwmesh_worker.mjs')))), pwmeshWasm);
for (const m of models) {
  const glb = readFileSync(m.glb);
  const { asset } = decoder.openAsset(glb);
  const primitive = asset.primitives()[0];
  asset.destroy();
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + glb.readUInt32LE(12))));
  const extension = json.meshes[primitive.mesh].primitives[primitive.primitive].extensions.EXT_mesh_progressive_wavelet;
  const levelBytes = (k) => glb.subarray(primitive.levels[k].byteOffset, primitive.levels[k].byteOffset + primitive.levels[k].byteLength);
  await levelByLevel(decoder, extension, levelBytes);
  await levelByLevel(remote, extension, levelBytes);
  const here = [], there = [];
  for (let r = 0; r < runs; ++r) {
    here.push(await levelByLevel(decoder, extension, levelBytes));
    there.push(await levelByLevel(remote, extension, levelBytes));
  }
  const med = (list, field) => median(list.map((x) => x[field]));
  const [wallHere, longestHere, wallThere, busyThere] = [med(here, 'wall'), med(here, 'longest'), med(there, 'wall'), med(there, 'busy')];
  console.log(`| ${m.name} | ${primitive.levels.length} | ${wallHere.toFixed(2)} | ${longestHere.toFixed(2)} | ${wallThere.toFixed(2)} | ` +
              `${busyThere.toFixed(2)} | ${(busyThere / wallHere).toFixed(2)} |`);
}
remote.terminate();

console.log(`\n${runs} runs of each, alternating; medians. The run's first pwmesh decode (${cold.name}, before V8 optimized the module) took ` +
            `${cold.ms.toFixed(1)} ms. Modules: pwmesh_loader.wasm ${kB(wasmFile)} kB, draco_decoder.wasm ${kB(require.resolve('draco3d/draco_decoder.wasm'))} kB.`);
