// Runs the Khronos glTF-Validator (npm package gltf-validator) on glTF files.
//
// usage: node tools/validate_gltf.js NODE_MODULES_DIR FILE...
// Prints one line per file with its counts, then each issue; exits 1 when any
// file has an error or a warning (infos and hints are printed, not counted).
'use strict';
const fs = require('fs');
const path = require('path');

const [modules, ...files] = process.argv.slice(2);
if (!modules || files.length === 0) {
  console.error('usage: node validate_gltf.js NODE_MODULES_DIR FILE...');
  process.exit(2);
}
const validator = require(path.join(path.resolve(modules), 'gltf-validator'));

async function validate(file) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) =>
      fs.promises.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((data) => new Uint8Array(data)),
  });
  const issues = report.issues;
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos, ${issues.numHints} hints`);
  for (const message of issues.messages) console.log(`  ${message.code} (severity ${message.severity}) ${message.pointer || ''}: ${message.message}`);
  return issues.numErrors + issues.numWarnings;
}

(async () => {
  let problems = 0;
  for (const file of files) problems += await validate(file);
  process.exit(problems > 0 ? 1 : 0);
})().catch((error) => {
  console.error(error);
  process.exit(2);
});
