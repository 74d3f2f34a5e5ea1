// Prints the official Foxglove JSON Schemas of @foxglove/schemas as one
// JSON object by title (foxglove.SceneUpdate, ...), for tests/foxglove_export.rs.
"use strict";
const s = require("@foxglove/schemas/jsonschema");
const out = {};
for (const v of Object.values(s)) if (v && typeof v === "object" && v.title) out[v.title] = v;
console.log(JSON.stringify(out));
