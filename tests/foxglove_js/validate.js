// Validates what check_mcap.py wrote (DIR/schemas.json, DIR/messages.jsonl)
// with ajv: bus channels against the schema the MCAP carries (the
// catalogue's), `foxglove.*` channels against the official schemas of
// @foxglove/schemas, which the embedded copy must equal.
//   node validate.js DIR      prints RESULT {validated, invalid, errors, embedded_differs}
"use strict";
const fs = require("fs");
const path = require("path");
const readline = require("readline");
const Ajv2020 = require("ajv/dist/2020").default;
const official = {};
for (const v of Object.values(require("@foxglove/schemas/jsonschema")))
  if (v && typeof v === "object" && v.title) official[v.title] = v;

const dir = process.argv[2];
const schemas = JSON.parse(fs.readFileSync(path.join(dir, "schemas.json")));
const ajv = new Ajv2020({ strict: false, validateFormats: false });
const r = { validated: 0, invalid: 0, errors: [], embedded_differs: [], official_used: [] };
const validators = {};
for (const [id, { name, schema }] of Object.entries(schemas)) {
  let s = schema;
  if (name.startsWith("foxglove.")) {
    if (JSON.stringify(official[name]) !== JSON.stringify(schema)) r.embedded_differs.push(name);
    s = official[name] || {};
    r.official_used.push(name);
  }
  validators[id] = ajv.compile(s);
}
const rl = readline.createInterface({ input: fs.createReadStream(path.join(dir, "messages.jsonl")) });
rl.on("line", (line) => {
  const m = JSON.parse(line);
  const v = validators[m.s];
  if (v(m.d)) r.validated++;
  else {
    r.invalid++;
    if (r.errors.length < 5) r.errors.push({ topic: m.t, errors: v.errors.slice(0, 2) });
  }
});
rl.on("close", () => console.log("RESULT " + JSON.stringify(r)));
