// generated/metals.gltf through the Khronos glTF validator (npm gltf-validator, from examples/web's
// package-lock.json): no error allowed, and the counts printed. The validator is first shown to fail: a copy
// with a base colour component above 1 (outside the schema's [0, 1]) must report an error.
// Usage: node gltf_validate.mjs <path to metals.gltf>
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '../../examples/web/package.json'));
const validator = require('gltf-validator');

async function validate(name, text) {
  const report = await validator.validateBytes(new TextEncoder().encode(text), { uri: name, format: 'gltf' });
  const i = report.issues;
  console.log(`${name}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
  for (const m of i.messages) console.log(`  [${m.severity}] ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  return report;
}

const file = process.argv[2];
if (!file) {
  console.error('usage: node gltf_validate.mjs <metals.gltf>');
  process.exit(2);
}
const text = fs.readFileSync(file, 'utf8');

// The check can fail: gold's unclamped red (1.06) put back must be an error.
const broken = JSON.parse(text);
broken.materials[0].pbrMetallicRoughness.baseColorFactor[0] = 1.06;
const bad = await validate('broken copy (baseColorFactor 1.06)', JSON.stringify(broken));
if (bad.issues.numErrors === 0) {
  console.error('FAIL: the validator accepted a baseColorFactor above 1');
  process.exit(1);
}

const report = await validate(path.basename(file), text);
const expected = JSON.parse(text).materials.length;
if (report.info?.materialCount !== undefined && report.info.materialCount !== expected) {
  console.error(`FAIL: the validator counted ${report.info.materialCount} materials, the file has ${expected}`);
  process.exit(1);
}
if (report.issues.numErrors > 0) {
  console.error(`FAIL: ${file} has ${report.issues.numErrors} validation errors`);
  process.exit(1);
}
console.log('PASS');
