// Validates glTF files with Khronos glTF-Validator (npm gltf-validator):
//   node .ci/gltf-validate.js FILE.glb|FILE.gltf ...
// Prints one line per file (errors / warnings / infos / hints, then each issue code with its
// count and first message) and exits 1 when any file has an error. NODE_PATH names the
// node_modules directory that holds gltf-validator (.ci/run installs it).
'use strict';
const fs = require('fs');
const validator = require('gltf-validator');

async function main(files) {
    let failed = 0;
    for (const file of files) {
        const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
            uri: file,
            maxIssues: 1000,
            externalResourceFunction: () => Promise.reject(new Error('no external resources')),
        });
        const n = report.issues;
        console.log(`${file}: ${n.numErrors} errors, ${n.numWarnings} warnings, ` +
                    `${n.numInfos} infos, ${n.numHints} hints`);
        const seen = new Map();
        for (const m of n.messages) {
            const key = `${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code}`;
            if (!seen.has(key)) seen.set(key, {count: 0, first: m});
            seen.get(key).count++;
        }
        for (const [key, v] of seen)
            console.log(`    ${key} x${v.count}: ${v.first.message} (${v.first.pointer || ''})`);
        if (n.numErrors > 0) failed = 1;
    }
    return failed;
}

main(process.argv.slice(2)).then((rc) => process.exit(rc), (e) => {
    console.error(String(e));
    process.exit(2);
});
