// The Khronos glTF validator on one file: prints its summary and every error, exits 1 if it
// found an error (warnings and infos are printed, not failed). Used by tests/gltf/gltf_test.sh.
// Usage: node validate.mjs NODE_MODULES_DIR FILE.glb
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import path from "node:path";

const [modules, file] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(modules), "noop.js"));
const validator = require("gltf-validator");
const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 1000 });
const { numErrors, numWarnings, numInfos } = report.issues;
console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos ` +
            `(validator ${report.validatorVersion}; ${report.info?.animationCount} animations, skins ${report.info?.hasSkins}, ` +
            `${report.info?.totalVertexCount} vertices)`);
for (const m of report.issues.messages) {
  if (m.severity <= 1) console.log(`  ${m.severity === 0 ? "error" : "warning"} ${m.code} at ${m.pointer}: ${m.message}`);
}
process.exit(numErrors > 0 ? 1 : 0);
