#!/usr/bin/env node
// Validates one .glb or .gltf with the Khronos glTF-Validator.
//
//   node scripts/validate_gltf.mjs FILE.glb|FILE.gltf
//
// Prints a one-line summary, then one line per reported issue. Exits 0 iff
// the validator reports 0 errors (warnings, infos and hints are allowed; an
// extension the validator does not know is the info UNSUPPORTED_EXTENSION).
// Exit 1: errors found; exit 2: usage, unreadable file or missing node tools.
//
// The validator comes from tools/node/node_modules (scripts/setup.sh installs
// it), resolved relative to this script, so it works from any directory.
import { createRequire } from 'node:module';
import { readFile } from 'node:fs/promises';
import path from 'node:path';

const kSeverityNames = ['error', 'warning', 'info', 'hint'];

function loadValidator() {
  const require = createRequire(new URL('../tools/node/package.json', import.meta.url));
  try {
    return require('gltf-validator');
  } catch (e) {
    console.error(`validate_gltf: cannot load gltf-validator from tools/node (run scripts/setup.sh): ${e.message}`);
    process.exit(2);
  }
}

async function main() {
  const file = process.argv[2];
  if (!file || process.argv.length !== 3) {
    console.error('usage: node scripts/validate_gltf.mjs FILE.glb|FILE.gltf');
    process.exit(2);
  }
  const validator = loadValidator();
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`validate_gltf: ${file}: ${e.message}`);
    process.exit(2);
  }
  const dir = path.dirname(path.resolve(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    writeTimestamp: false,
    // .gltf files reference buffers and images by relative URI.
    externalResourceFunction: async (uri) =>
      new Uint8Array(await readFile(path.join(dir, decodeURIComponent(uri)))),
  });
  const issues = report.issues;
  console.log(
    `${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
      `${issues.numInfos} infos, ${issues.numHints} hints (glTF-Validator ${report.validatorVersion})`);
  for (const m of issues.messages) {
    const where = m.pointer ? ` ${m.pointer}` : '';
    console.log(`  ${kSeverityNames[m.severity] ?? m.severity} ${m.code}${where}: ${m.message}`);
  }
  process.exit(issues.numErrors === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(`validate_gltf: ${e?.message ?? e}`);
  process.exit(2);
});
