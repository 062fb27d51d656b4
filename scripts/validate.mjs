// Runs the Khronos glTF-Validator over files and folders; see validate.sh.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

const require = createRequire(path.join(process.env.CURVIFY_NPM_CACHE, 'package.json'));
const validator = require('gltf-validator');

function collect(target, out) {
  const stat = fs.statSync(target, { throwIfNoEntry: false });
  if (!stat) {
    out.push({ missing: target });
  } else if (stat.isDirectory()) {
    for (const name of fs.readdirSync(target).sort()) {
      const child = path.join(target, name);
      const s = fs.statSync(child);
      if (s.isDirectory() || /\.(gltf|glb)$/i.test(name)) collect(child, out);
    }
  } else {
    out.push({ file: target });
  }
  return out;
}

const severity = ['error', 'warning', 'info', 'hint'];
let files = 0, errors = 0, warnings = 0, failed = 0;
for (const entry of process.argv.slice(2).flatMap((arg) => collect(arg, []))) {
  if (entry.missing) {
    console.log(`${entry.missing}: not found`);
    failed++;
    continue;
  }
  const file = entry.file;
  const folder = path.dirname(file);
  files++;
  try {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      maxIssues: 0,
      externalResourceFunction: (uri) =>
        new Promise((resolve, reject) => {
          try {
            resolve(new Uint8Array(fs.readFileSync(path.join(folder, decodeURIComponent(uri)))));
          } catch (e) {
            reject(e.toString());
          }
        }),
    });
    const i = report.issues;
    errors += i.numErrors;
    warnings += i.numWarnings;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos`);
    for (const m of i.messages)
      if (m.severity <= 1) console.log(`  ${severity[m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  } catch (e) {
    console.log(`${file}: validator failed: ${e}`);
    failed++;
  }
}
console.log(`${files} files: ${errors} errors, ${warnings} warnings${failed ? `, ${failed} unreadable` : ''}`);
process.exit(errors > 0 || failed > 0 ? 1 : 0);
