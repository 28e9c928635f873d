// Runs the official Khronos glTF-Validator on each file named on the command line.
// Prints one line per file and the errors it found; exits 1 if any file has an error.
//
//   node tests/interop/validate.mjs out1.glb out2.gltf ...
import { readFile } from "node:fs/promises";
import path from "node:path";
import validator from "gltf-validator";

// --codes: print one JSON line per file, {"file", "errors": [codes]}, and exit 0.
const codesOnly = process.argv[2] === "--codes";
const files = process.argv.slice(codesOnly ? 3 : 2);
if (files.length === 0) {
  console.error("usage: validate.mjs FILE...");
  process.exit(2);
}

let failed = 0;
for (const file of files) {
  const bytes = new Uint8Array(await readFile(file));
  const dir = path.dirname(file);
  let result;
  try {
    result = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0,
      externalResourceFunction: (uri) =>
        readFile(path.resolve(dir, decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
    });
  } catch (e) {
    console.log(`FAIL ${file}: validator could not read it: ${e}`);
    failed++;
    continue;
  }
  const { numErrors, numWarnings, numInfos, messages } = result.issues;
  if (codesOnly) {
    const errors = [...new Set(messages.filter((m) => m.severity === 0).map((m) => m.code))];
    console.log(JSON.stringify({ file, errors }));
    continue;
  }
  const warnings = [...new Set(messages.filter((m) => m.severity === 1).map((m) => m.code))];
  if (numErrors > 0) {
    failed++;
    console.log(`FAIL ${file}: ${numErrors} errors`);
    for (const m of messages.filter((m) => m.severity === 0).slice(0, 20)) {
      console.log(`  ${m.code} at ${m.pointer ?? "?"}: ${m.message}`);
    }
  } else {
    console.log(
      `ok ${file}: 0 errors, ${numWarnings} warnings${warnings.length ? " (" + warnings.join(", ") + ")" : ""}, ${numInfos} infos`
    );
  }
}
process.exit(failed > 0 && !codesOnly ? 1 : 0);
