#!/usr/bin/env node
// Validates every EXT_mesh_progressive_wavelet object in glTF (.gltf JSON) and
// GLB files against the extension's JSON schema (draft 2020-12, with ajv from
// tools/node). With --rules it also checks the spec's document-level validity
// rules (layout of the level buffer views, accessors, extensionsUsed/Required)
// and, when the level bytes are at hand, the stream header against the JSON.
//
//   node scripts/validate_extension_schema.mjs [--rules] [--allow-none] FILE...
//
// Exit status: 0 when every file is valid, 1 when some object or rule is not,
// 2 for usage errors, unreadable files and a missing tools/node install.
import { createRequire } from 'node:module';
import { readFileSync, existsSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const kName = 'EXT_mesh_progressive_wavelet';
const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const schemaDir = join(root, 'extension-spec', kName, 'schema');

function usage(message) {
  if (message) console.error(`validate_extension_schema: ${message}`);
  console.error('usage: node scripts/validate_extension_schema.mjs [--rules] [--allow-none] FILE...');
  process.exit(2);
}

// ---------------------------------------------------------------- schema

function loadValidator() {
  const require = createRequire(join(root, 'tools', 'node', 'package.json'));
  let Ajv2020;
  try {
    Ajv2020 = require('ajv/dist/2020').default;
  } catch {
    console.error('validate_extension_schema: ajv is not installed in tools/node (run scripts/setup.sh)');
    process.exit(2);
  }
  const read = (name) => JSON.parse(readFileSync(join(schemaDir, name), 'utf8'));
  try {
    const ajv = new Ajv2020({ allErrors: true, strict: true });
    ajv.addSchema(read('glTFid.schema.json'));
    ajv.addSchema(read('glTFProperty.schema.json'));
    return ajv.compile(read(`mesh.primitive.${kName}.schema.json`));
  } catch (e) {
    console.error(`validate_extension_schema: the schema in ${schemaDir} does not compile: ${e.message}`);
    process.exit(2);
  }
}

// ---------------------------------------------------------------- input files

class InputError extends Error {}

// Returns { json, bin } where bin is the GLB BIN chunk (or null).
function readGltf(path) {
  let bytes;
  try {
    bytes = readFileSync(path);
  } catch (e) {
    throw new InputError(`cannot read the file (${e.code || e.message})`);
  }
  if (bytes.length >= 4 && bytes.toString('latin1', 0, 4) === 'glTF') {
    if (bytes.length < 20) throw new InputError('GLB is shorter than its header');
    const version = bytes.readUInt32LE(4);
    const length = bytes.readUInt32LE(8);
    if (version !== 2) throw new InputError(`GLB version ${version} is not 2`);
    if (length > bytes.length) throw new InputError(`GLB header says ${length} bytes, the file has ${bytes.length}`);
    const jsonLength = bytes.readUInt32LE(12);
    if (bytes.readUInt32LE(16) !== 0x4e4f534a) throw new InputError('GLB first chunk is not JSON');
    if (20 + jsonLength > length) throw new InputError('GLB JSON chunk runs past the end of the file');
    let bin = null;
    const binStart = 20 + jsonLength;
    if (binStart + 8 <= length && bytes.readUInt32LE(binStart + 4) === 0x004e4942) {
      const binLength = bytes.readUInt32LE(binStart);
      if (binStart + 8 + binLength > length) throw new InputError('GLB BIN chunk runs past the end of the file');
      bin = bytes.subarray(binStart + 8, binStart + 8 + binLength);
    }
    return { json: parseJson(bytes.subarray(20, 20 + jsonLength).toString('utf8')), bin };
  }
  return { json: parseJson(bytes.toString('utf8')), bin: null };
}

function parseJson(text) {
  try {
    return JSON.parse(text.replace(/^\uFEFF/, ''));
  } catch (e) {
    throw new InputError(`not valid JSON (${e.message})`);
  }
}

// The bytes of buffer `index`, or null when they are not at hand.
function bufferBytes(doc, index, bin, baseDir) {
  const buffer = doc.buffers?.[index];
  if (!buffer) return null;
  if (buffer.uri === undefined) return index === 0 ? bin : null;
  if (buffer.uri.startsWith('data:')) {
    const comma = buffer.uri.indexOf(',');
    if (comma < 0 || !buffer.uri.slice(0, comma).endsWith(';base64')) return null;
    return Buffer.from(buffer.uri.slice(comma + 1), 'base64');
  }
  const path = join(baseDir, decodeURIComponent(buffer.uri));
  return existsSync(path) ? readFileSync(path) : null;
}

// ---------------------------------------------------------------- rules

const kComponents = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };

// Parses the fixed header, the attribute table and the level table (Appendix A.3).
function readStreamHeader(bytes) {
  if (bytes.length < 25) return { error: `level 0 has only ${bytes.length} bytes` };
  if (bytes.toString('latin1', 0, 4) !== 'PWMW') return { error: 'level 0 does not start with the magic "PWMW"' };
  const header = { versionMajor: bytes[4], versionMinor: bytes[5], levels: [], attributes: [] };
  const levelCount = bytes[24];
  if (levelCount < 1 || levelCount > 64) return { error: `stream header declares ${levelCount} levels` };
  let p = 25;
  const cut = { error: 'stream header is cut off' };
  if (p >= bytes.length) return cut;
  const attributeCount = bytes[p++];
  for (let i = 0; i < attributeCount; ++i) {
    if (p >= bytes.length) return cut;
    const n = bytes[p++];
    if (p + n + 6 > bytes.length) return cut;
    const a = { name: bytes.toString('latin1', p, p + n) };
    p += n;
    a.kind = bytes[p++];
    a.components = bytes[p++];
    a.bits = bytes[p++];
    a.normalized = bytes[p++] !== 0;
    a.componentType = bytes.readUInt16LE(p);
    p += 2;
    if (a.kind === 0) p += 4 * (a.components + 1);
    header.attributes.push(a);
  }
  // Unsigned LEB128 of at most `maxBytes` bytes, as a BigInt; null when cut off or too long.
  const leb = (maxBytes) => {
    let value = 0n;
    for (let i = 0; i < maxBytes; ++i) {
      if (p >= bytes.length) return null;
      const b = bytes[p++];
      value |= BigInt(b & 0x7f) << BigInt(7 * i);
      if (!(b & 0x80)) return value;
    }
    return null;
  };
  // A var: at most 5 bytes, fitting 32 bits.
  const varint = () => {
    const v = leb(5);
    return v !== null && v <= 0xffffffffn ? Number(v) : null;
  };
  const unzigzag = (z) => (z & 1n ? -(z >> 1n) - 1n : z >> 1n);
  const wedges = header.attributes.length > 0;
  const malformed = { error: 'level table is cut off or malformed' };
  // Entry 0 in full; later entries against the predictions of spec A.3 (version 10 and later).
  for (let k = 0; k < levelCount; ++k) {
    if (k === 0) {
      const a = varint(), b = varint(), w = wedges ? varint() : 0, n = varint();
      if (a === null || b === null || w === null || n === null) return malformed;
      header.levels.push({ vertexCount: a, triangleCount: b, wedgeCount: a + w, payload: n });
      continue;
    }
    const prev = header.levels[k - 1];
    const lastAdded = BigInt(k === 1 ? prev.vertexCount : prev.vertexCount - header.levels[k - 2].vertexCount);
    const lastLength = BigInt(k === 1 ? prev.payload : prev.byteLength);
    const growth = leb(9);
    if (growth === null) return malformed;
    const flagBits = wedges ? 2n : 1n;
    const added = (3n * BigInt(prev.vertexCount) + 4n) / 8n + unzigzag(growth >> flagBits);
    if (added < 1n || added > 0xffffffffn) return { error: `level ${k} adds no vertices or too many` };
    const extraTriangles = growth & 1n ? added : (() => { const v = varint(); return v === null ? null : BigInt(v); })();
    if (extraTriangles === null) return malformed;
    let extraWedges = 0n;
    if (wedges && !(growth & 2n)) {
      const v = varint();
      if (v === null) return malformed;
      extraWedges = BigInt(v);
    }
    const residual = leb(9);
    if (residual === null) return malformed;
    const predicted = lastAdded === 0n ? 0n : (added * lastLength * 7n) / (8n * lastAdded);
    const length = predicted + unzigzag(residual);
    if (length < 0n || length > 0xffffffffn) return { error: `level ${k} byte length out of range` };
    header.levels.push({ vertexCount: prev.vertexCount + Number(added),
                         triangleCount: prev.triangleCount + Number(added + extraTriangles),
                         wedgeCount: prev.wedgeCount + Number(added + extraWedges), byteLength: Number(length) });
  }
  header.headerBytes = p;
  header.levels[0].byteLength = p + header.levels[0].payload;
  return { header };
}

// Checks the validity rules of the spec for one primitive; returns problems and warnings.
function checkRules(doc, primitive, ext, context) {
  const problems = [];
  const warnings = [];
  const accessors = doc.accessors || [];
  const views = doc.bufferViews || [];
  const levels = ext.levels;
  const last = levels.length - 1;

  // Rules 13 and 14 (extensionsUsed / extensionsRequired) are checked below, once rule 9 is known.
  if (primitive.mode !== undefined && primitive.mode !== 4) problems.push(`mode is ${primitive.mode}, must be 4 (TRIANGLES)`);
  if (Array.isArray(primitive.targets) && primitive.targets.length > 0) problems.push('the primitive has morph targets');
  if (primitive.extensions?.KHR_draco_mesh_compression) problems.push('the primitive also uses KHR_draco_mesh_compression');

  // Rule 5: the same attribute keys and accessors.
  const own = primitive.attributes || {};
  for (const key of Object.keys(ext.attributes)) {
    if (!(key in own)) problems.push(`attributes.${key} is not an attribute of the primitive`);
    else if (own[key] !== ext.attributes[key])
      problems.push(`attributes.${key} is accessor ${ext.attributes[key]}, the primitive uses ${own[key]}`);
  }
  for (const key of Object.keys(own))
    if (!(key in ext.attributes)) problems.push(`the primitive's attribute ${key} is missing from the extension's attributes`);

  // Rules 6-9: accessors.
  const attributeAccessors = [];
  for (const [key, index] of Object.entries(ext.attributes)) {
    const a = accessors[index];
    if (!a) problems.push(`attributes.${key}: accessor ${index} does not exist`);
    else attributeAccessors.push([key, a]);
  }
  const position = accessors[ext.attributes.POSITION];
  if (position && (position.type !== 'VEC3' || position.componentType !== 5126))
    problems.push('the POSITION accessor must be VEC3 FLOAT (5126)');
  const indices = primitive.indices === undefined ? undefined : accessors[primitive.indices];
  if (primitive.indices === undefined) problems.push('the primitive has no indices');
  else if (!indices) problems.push(`indices: accessor ${primitive.indices} does not exist`);
  const all = attributeAccessors.map(([, a]) => a).concat(indices ? [indices] : []);
  const withView = all.filter((a) => a.bufferView !== undefined).length;
  const hasFallback = withView === all.length;
  if (withView !== 0 && withView !== all.length)
    problems.push('some of the primitive\'s accessors have a bufferView and some do not (all or none)');
  if (attributeAccessors.length > 0) {
    const count = attributeAccessors[0][1].count;
    for (const [key, a] of attributeAccessors)
      if (a.count !== count) problems.push(`accessor of ${key} has count ${a.count}, the others ${count}`);
    let level = -1;
    if (hasFallback && count === levels[0].vertexCount) level = 0;
    else if (count === levels[last].vertexCount) level = last;
    if (level < 0) {
      problems.push(`attribute accessors have count ${count}; it must be vertexCount of ` +
                    (hasFallback ? 'level 0 or the last level' : 'the last level (there is no fallback)'));
    } else if (indices && indices.count !== 3 * levels[level].triangleCount) {
      problems.push(`indices count ${indices.count} is not 3 x triangleCount of level ${level} (${levels[level].triangleCount})`);
    }
  }

  const used = doc.extensionsUsed || [];
  const required = doc.extensionsRequired || [];
  if (!used.includes(kName)) problems.push(`${kName} is not in extensionsUsed`);
  if (!hasFallback && withView === 0 && !required.includes(kName))
    problems.push(`the primitive has no fallback, so ${kName} must be in extensionsRequired`);
  if (hasFallback && required.includes(kName)) warnings.push(`${kName} is required although the primitive has a fallback`);

  // Rule 1: order of the levels.
  for (let k = 1; k < levels.length; ++k) {
    if (levels[k].vertexCount <= levels[k - 1].vertexCount) problems.push(`levels[${k}].vertexCount does not increase`);
    if (levels[k].triangleCount <= levels[k - 1].triangleCount) problems.push(`levels[${k}].triangleCount does not increase`);
    if (levels[k].error > levels[k - 1].error) warnings.push(`levels[${k}].error is larger than levels[${k - 1}].error`);
  }
  if (levels[last].error !== 0) problems.push(`the last level's error is ${levels[last].error}, must be 0`);

  // Rule 3: the level buffer views.
  const levelViews = [];
  const seen = new Set();
  levels.forEach((level, k) => {
    const view = views[level.bufferView];
    if (!view) {
      problems.push(`levels[${k}].bufferView ${level.bufferView} does not exist`);
      return;
    }
    if (seen.has(level.bufferView)) problems.push(`levels[${k}].bufferView ${level.bufferView} is used by two levels`);
    seen.add(level.bufferView);
    if (view.byteLength !== level.byteLength)
      problems.push(`levels[${k}].byteLength ${level.byteLength} differs from bufferView ${level.bufferView}'s ${view.byteLength}`);
    if (view.byteStride !== undefined) problems.push(`bufferView ${level.bufferView} of levels[${k}] has a byteStride`);
    levelViews.push(view);
  });

  // Rule 4: one buffer, contiguous at its end; or one buffer per level.
  if (levelViews.length === levels.length) {
    const offset = (v) => v.byteOffset || 0;
    const oneBuffer = levelViews.every((v) => v.buffer === levelViews[0].buffer);
    if (oneBuffer && levels.length > 1 || levels.length === 1 && !ownsBuffer(doc, levels[0].bufferView)) {
      for (let k = 1; k < levelViews.length; ++k)
        if (offset(levelViews[k]) !== offset(levelViews[k - 1]) + levelViews[k - 1].byteLength)
          problems.push(`levels[${k}] does not start where levels[${k - 1}] ends`);
      const buffer = levelViews[0].buffer;
      const start = offset(levelViews[0]);
      const allLevelViews = allExtensionLevelViews(doc);
      views.forEach((v, i) => {
        if (v.buffer === buffer && !allLevelViews.has(i) && offset(v) + v.byteLength > start)
          problems.push(`bufferView ${i} is not level data but extends past the start of levels[0] (rule 4)`);
      });
      let end = 0;
      for (const i of allLevelViews) if (views[i]?.buffer === buffer) end = Math.max(end, offset(views[i]) + views[i].byteLength);
      const byteLength = doc.buffers?.[buffer]?.byteLength;
      if (byteLength !== end) problems.push(`the level data ends at byte ${end} of buffer ${buffer}, not at its end (${byteLength})`);
    } else {
      levels.forEach((level, k) => {
        if (!ownsBuffer(doc, level.bufferView))
          problems.push(`levels[${k}]: the levels share no single buffer, so each must fill a buffer of its own`);
      });
    }
  }
  return { problems, warnings, context };
}

// Whether bufferView `index` covers the whole of its buffer and no other view uses that buffer.
function ownsBuffer(doc, index) {
  const view = doc.bufferViews[index];
  const buffer = doc.buffers?.[view.buffer];
  if (!buffer || (view.byteOffset || 0) !== 0 || view.byteLength !== buffer.byteLength) return false;
  return doc.bufferViews.every((v, i) => i === index || v.buffer !== view.buffer);
}

function allExtensionLevelViews(doc) {
  const set = new Set();
  for (const mesh of doc.meshes || [])
    for (const primitive of mesh.primitives || [])
      for (const level of primitive.extensions?.[kName]?.levels || []) set.add(level.bufferView);
  return set;
}

// Rule 2 and part of rule 6, when level 0's bytes are available.
function checkStream(doc, ext, bin, baseDir) {
  const problems = [];
  const view = doc.bufferViews?.[ext.levels[0].bufferView];
  if (!view) return { problems, note: null };
  const bytes = bufferBytes(doc, view.buffer, bin, baseDir);
  if (!bytes) return { problems, note: 'level bytes not available; stream header checks skipped' };
  const start = view.byteOffset || 0;
  if (start + view.byteLength > bytes.length) {
    problems.push(`bufferView ${ext.levels[0].bufferView} runs past the end of buffer ${view.buffer}`);
    return { problems, note: null };
  }
  const { header, error } = readStreamHeader(bytes.subarray(start, start + view.byteLength));
  if (error) {
    problems.push(`stream header: ${error}`);
    return { problems, note: null };
  }
  if (header.versionMajor !== ext.version) problems.push(`version ${ext.version} but the stream is version ${header.versionMajor}`);
  if (header.levels.length !== ext.levels.length)
    problems.push(`${ext.levels.length} levels in the JSON, ${header.levels.length} in the stream header`);
  header.levels.forEach((entry, k) => {
    const level = ext.levels[k];
    if (!level) return;
    for (const [json, stream] of [['vertexCount', 'wedgeCount'], ['triangleCount', 'triangleCount'], ['byteLength', 'byteLength']])
      if (level[json] !== entry[stream]) problems.push(`levels[${k}].${json} is ${level[json]}, the stream header says ${entry[stream]}`);
  });
  const names = header.attributes.map((a) => a.name);
  const keys = Object.keys(ext.attributes).filter((k) => k !== 'POSITION');
  if (names.slice().sort().join(',') !== keys.slice().sort().join(','))
    problems.push(`attributes [${keys}] differ from the stream's attribute table [${names}]`);
  for (const a of header.attributes) {
    const accessor = doc.accessors?.[ext.attributes[a.name]];
    if (!accessor) continue;
    if (accessor.componentType !== a.componentType || Boolean(accessor.normalized) !== a.normalized ||
        kComponents[accessor.type] !== a.components)
      problems.push(`accessor of ${a.name} does not match the stream's descriptor (componentType ${a.componentType}, ` +
                    `normalized ${a.normalized}, ${a.components} components)`);
  }
  return { problems, note: null };
}

// ---------------------------------------------------------------- main

const args = process.argv.slice(2);
const rules = args.includes('--rules');
const allowNone = args.includes('--allow-none');
const files = args.filter((a) => !a.startsWith('--'));
for (const a of args) if (a.startsWith('--') && a !== '--rules' && a !== '--allow-none') usage(`unknown option ${a}`);
if (files.length === 0) usage('no input files');

const validate = loadValidator();
let invalid = false;
let unreadable = false;

for (const file of files) {
  let input;
  try {
    input = readGltf(file);
  } catch (e) {
    if (!(e instanceof InputError)) throw e;
    console.error(`${file}: ${e.message}`);
    unreadable = true;
    continue;
  }
  const doc = input.json;
  let found = 0;
  let fileValid = true;
  (doc.meshes || []).forEach((mesh, m) => {
    (mesh.primitives || []).forEach((primitive, p) => {
      const ext = primitive.extensions?.[kName];
      if (ext === undefined) return;
      ++found;
      const where = `${file}: meshes[${m}].primitives[${p}].extensions.${kName}`;
      if (!validate(ext)) {
        fileValid = false;
        for (const e of validate.errors) console.error(`${where}${e.instancePath || ''}: ${e.message}`);
        return;
      }
      if (!rules) return;
      const result = checkRules(doc, primitive, ext);
      const stream = checkStream(doc, ext, input.bin, dirname(file));
      for (const w of result.warnings) console.error(`${where}: warning: ${w}`);
      if (stream.note) console.error(`${where}: note: ${stream.note}`);
      for (const problem of result.problems.concat(stream.problems)) {
        fileValid = false;
        console.error(`${where}: ${problem}`);
      }
    });
  });
  if (found === 0 && !allowNone) {
    console.error(`${file}: no ${kName} object found`);
    fileValid = false;
  }
  if (!fileValid) invalid = true;
  else console.log(`${file}: ${found} ${kName} object(s) valid${rules ? ' (schema and rules)' : ''}`);
}
process.exit(unreadable ? 2 : invalid ? 1 : 0);
