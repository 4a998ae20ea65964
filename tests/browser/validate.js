// Khronos glTF validator on each .glb given: prints the counts and every
// message; exits 1 on any error or any warning (accessors, animation samplers,
// meshes: every warning the validator gives is about the data).
'use strict';
const fs = require('fs');
const validator = require('gltf-validator');

async function main() {
  let bad = 0;
  for (const file of process.argv.slice(2)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)),
                                                 { maxIssues: 1000 });
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
                `${i.numHints} hints`);
    for (const m of i.messages)
      if (m.severity <= 1) console.log(`  ${m.severity ? 'warning' : 'error'} ${m.code} ${m.pointer || ''}: ${m.message}`);
    if (i.numErrors || i.numWarnings) bad = 1;
  }
  process.exit(bad);
}
main().catch((e) => { console.error(e); process.exit(1); });
