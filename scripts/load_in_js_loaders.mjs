#!/usr/bin/env node
// Loads one .glb or .gltf the way viewers without EXT_mesh_progressive_wavelet
// do, with glTF-Transform (NodeIO) and with three.js's GLTFLoader run headless.
//
//   node scripts/load_in_js_loaders.mjs FILE.glb|FILE.gltf
//
// Prints one JSON object:
//   {"gltfTransform": {"ok", "error", "meshes", "primitives", "vertices", "warnings"},
//    "three": {"ok", "error", "meshes", "vertices", "nonZeroPositions", "warnings"}}
// where vertices counts the fallback's POSITION elements. Exit 0 when the
// object was printed (whatever the loaders said), 2 on usage or missing tools.
//
// Headless Node has no image decoder: three.js's texture loads fail and are
// reported as warnings; the geometry is what this checks. Buffers outside the
// file are handed to three.js as data: URIs (Node's fetch reads no file: URLs).
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileLoadingManager, installBrowserGlobals } from './three_in_node.mjs';

const file = process.argv[2];
if (!file) {
  console.error('usage: node scripts/load_in_js_loaders.mjs FILE.glb|FILE.gltf');
  process.exit(2);
}
const require = createRequire(new URL('../tools/node/package.json', import.meta.url));
let core, three, GLTFLoader;
try {
  core = await import(require.resolve('@gltf-transform/core'));
  // The ES module build, the one GLTFLoader itself imports.
  const threeRoot = path.join(path.dirname(require.resolve('three')), '..');
  three = await import(path.join(threeRoot, 'build/three.module.js'));
  ({ GLTFLoader } = await import(path.join(threeRoot, 'examples/jsm/loaders/GLTFLoader.js')));
  installBrowserGlobals();
} catch (e) {
  console.error(`load_in_js_loaders: cannot load the node tools (run scripts/setup.sh): ${e.message}`);
  process.exit(2);
}

// Runs fn with console.warn/error/info collected into `warnings`.
async function capturingConsole(warnings, fn) {
  const original = { warn: console.warn, error: console.error, info: console.info };
  console.warn = console.error = console.info = (...args) => warnings.push(args.map(String).join(' '));
  try {
    return await fn();
  } finally {
    Object.assign(console, original);
  }
}

async function withGltfTransform() {
  const warnings = [];
  try {
    return await capturingConsole(warnings, () => readWithGltfTransform(warnings));
  } catch (e) {
    return { ok: false, error: String(e.message || e), warnings };
  }
}

async function readWithGltfTransform(warnings) {
  {
    const document = await new core.NodeIO().read(file);
    let primitives = 0, vertices = 0;
    const meshes = document.getRoot().listMeshes();
    for (const mesh of meshes)
      for (const primitive of mesh.listPrimitives()) {
        ++primitives;
        const position = primitive.getAttribute('POSITION');
        if (position) vertices += position.getCount();
      }
    return { ok: true, error: null, meshes: meshes.length, primitives, vertices, warnings };
  }
}

async function withThree() {
  const warnings = [];
  try {
    return await capturingConsole(warnings, () => readWithThree(warnings));
  } catch (e) {
    return { ok: false, error: String(e.message || e), warnings };
  }
}

async function readWithThree(warnings) {
  {
    const loader = new GLTFLoader(fileLoadingManager(three, file));
    const bytes = readFileSync(file);
    const data = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
    const gltf = await new Promise((resolve, reject) => loader.parse(data, '', resolve, reject));
    let meshes = 0, vertices = 0, nonZeroPositions = false;
    gltf.scene.traverse((object) => {
      if (!object.isMesh) return;
      ++meshes;
      const position = object.geometry.getAttribute('position');
      vertices += position.count;
      nonZeroPositions = nonZeroPositions || position.array.some((x) => x !== 0);
    });
    return { ok: true, error: null, meshes, vertices, nonZeroPositions, warnings };
  }
}

console.log(JSON.stringify({ gltfTransform: await withGltfTransform(), three: await withThree() }));
