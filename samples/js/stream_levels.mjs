#!/usr/bin/env node
// stream_levels.cpp in JavaScript, on the WebAssembly loader: reads a model in
// byte ranges, as a page's fetch() with Range headers would, shows the base
// mesh after the first level's range and refines it as each further range
// arrives. Its output is the C++ sample's, line for line.
//
//   node samples/js/stream_levels.mjs PWMESH_LOADER.wasm model.glb
//   node samples/js/stream_levels.mjs PWMESH_LOADER.wasm --split-levels model.glb
//
// PWMESH_LOADER.wasm is build/release/wasm/pwmesh_loader.wasm (cmake --install
// also puts it, with loader/js/, in share/pwmesh/js).
import { closeSync, openSync, readSync, statSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { createDecoder } from '../../loader/js/pwmesh_loader.mjs';

// Stands in for fetch(url, { headers: { Range: `bytes=${offset}-${offset + length - 1}` } }).
function fetchRange(file, offset, length) {
  const bytes = new Uint8Array(length);
  const fd = openSync(file, 'r');
  try {
    const read = readSync(fd, bytes, 0, length, offset);
    return bytes.subarray(0, read);
  } finally {
    closeSync(fd);
  }
}

const args = process.argv.slice(2);
const splitLevels = args.length === 3 && args[1] === '--split-levels';
if (args.length !== 2 && !splitLevels) {
  console.error('usage: stream_levels.mjs PWMESH_LOADER.wasm [--split-levels] model.glb');
  process.exit(2);
}
const file = args[args.length - 1];
const decoder = await createDecoder(readFileSync(args[0]));
const fail = (message) => {
  console.error(`stream_levels: ${message}`);
  process.exit(1);
};

// 1. The document: a .glb's first 20 bytes say how long its JSON is (the levels come after it).
const prefix = decoder.glbPrefixSize(fetchRange(file, 0, 20));
const document = fetchRange(file, 0, prefix.status.ok ? prefix.size : statSync(file).size);
const { status, asset } = decoder.openAsset(document);
if (!status.ok) fail(`${file}: ${status.message}`);

// 2. One range per level, coarsest first.
asset.primitives().forEach((info, p) => {
  const { status: created, mesh } = asset.createMesh(p);
  if (!created.ok) fail(created.message);
  console.log(`primitive ${p} (mesh ${info.mesh})`);
  info.levels.forEach((level, k) => {
    if (splitLevels && level.uri === '') fail(`level ${k} is not in a file of its own`);
    // An empty uri is the .glb itself; otherwise a file next to it (the loader
    // has refused URIs that are absolute or climb out with "..").
    const source = level.uri === '' ? file : path.join(path.dirname(file), level.uri);
    const decoded = mesh.decodeNext(fetchRange(source, level.byteOffset, level.byteLength));
    if (!decoded.ok) fail(`${source}: level ${k}: ${decoded.message}`);
    // What an engine uploads: the new vertices, the rewritten and the new triangles.
    const delta = mesh.delta();
    const view = mesh.view();
    console.log(`  range ${level.byteOffset}+${level.byteLength} -> level ${k}: ${view.vertexCount} vertices (+${delta.appendedVertices.count}), ` +
                `${view.triangleCount} triangles (+${delta.appendedTriangles.count}, ${delta.rewrittenTriangles.length} rewritten)`);
  });
  mesh.destroy();
});
asset.destroy();
