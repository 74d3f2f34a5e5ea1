// Test clients for tests/foxglove_*.rs, against a running `oberon foxglove`.
//   node client.js live URL_WITH_TOKEN URL_WITHOUT_TOKEN SECONDS
//     the official @foxglove/ws-protocol client (foxglove.websocket.v1):
//     subscribes to every channel, validates every message against its
//     advertised schema (ajv), checks the scene, publishes PID_SETPOINT
//     with the token and tries without it.
//   node client.js sdk URL SECONDS      a raw client offering only foxglove.sdk.v1
//   node client.js stall URL SECONDS    subscribes to everything, never reads
//   node client.js hostile URL          malformed input; checks the connection stays
//   node client.js rate URL SECONDS     messages/s and bytes/s forwarded to one client
// Prints one line `RESULT <json>`; the Rust test asserts on it.
"use strict";
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const Ajv2020 = require("ajv/dist/2020").default;

const [mode, url, ...rest] = process.argv.slice(2);
const ajv = new Ajv2020({ strict: false, allErrors: false, validateFormats: false });
const validators = new Map();
function validatorFor(ch) {
  if (!validators.has(ch.id)) validators.set(ch.id, ajv.compile(JSON.parse(ch.schema)));
  return validators.get(ch.id);
}
function done(result) {
  console.log("RESULT " + JSON.stringify(result));
  process.exit(0);
}
const decoder = new TextDecoder();

// Frames used by derived messages, and frames the transforms reach.
function framesUsed(schemaName, msg, out) {
  if (schemaName === "foxglove.SceneUpdate") for (const e of msg.entities) out.add(e.frame_id);
  if (schemaName === "foxglove.PointCloud" || schemaName === "foxglove.PosesInFrame") out.add(msg.frame_id);
}

function live(urlTok, urlNoTok, seconds) {
  const r = {
    serverInfo: null, channels: 0, topics: [], counts: {}, invalid: [], validated: 0,
    targets: null, world: null, frames: [], unreachable: [], published: false,
    refusedWithoutToken: null, statuses: [],
  };
  const used = new Set();
  const edges = new Map();
  const client = new FoxgloveClient({ ws: new WebSocket(urlTok, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const channels = new Map();
  const subs = new Map();
  let pubChannel = null, pubSent = false;
  client.on("serverInfo", (info) => { r.serverInfo = info; });
  client.on("status", (s) => r.statuses.push(s));
  client.on("error", (e) => r.statuses.push({ level: 9, message: String(e) }));
  client.on("advertise", (list) => {
    for (const ch of list) {
      channels.set(ch.id, ch);
      subs.set(client.subscribe(ch.id), ch);
    }
    r.channels = channels.size;
    r.topics = [...channels.values()].map((c) => c.topic).sort();
  });
  client.on("message", ({ subscriptionId, data }) => {
    const ch = subs.get(subscriptionId);
    if (!ch) return;
    const msg = JSON.parse(decoder.decode(data));
    r.counts[ch.topic] = (r.counts[ch.topic] || 0) + 1;
    const v = validatorFor(ch);
    if (v(msg)) r.validated++;
    else if (r.invalid.length < 10) r.invalid.push({ topic: ch.topic, errors: v.errors.slice(0, 3) });
    framesUsed(ch.schemaName, msg, used);
    if (ch.schemaName === "foxglove.FrameTransforms")
      for (const t of msg.transforms) edges.set(t.child_frame_id, t.parent_frame_id);
    if (ch.topic === "/scene/world") {
      r.targets = msg.entities.filter((e) => e.id.startsWith("target/")).map((e) => ({
        id: e.id, x: e.spheres[0].pose.position.x, y: e.spheres[0].pose.position.y,
      }));
    }
    if (ch.topic === "/SIM_WORLD") r.world = msg.landmarks;
    if (!pubSent && r.counts["/HEADING"] && r.targets && Object.keys(r.counts).includes("/tf")) {
      pubSent = true;
      pubChannel = client.advertise({ topic: "/PID_SETPOINT", encoding: "json", schemaName: "PidSetpoint" });
      setTimeout(() => {
        client.sendMessage(pubChannel, new TextEncoder().encode(JSON.stringify({ heading: 0.785, mode: "manual" })));
        r.published = true;
      }, 200);
      withoutToken();
    }
  });
  function withoutToken() {
    const c2 = new FoxgloveClient({ ws: new WebSocket(urlNoTok, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
    const statuses = [];
    c2.on("status", (s) => statuses.push(s));
    c2.on("serverInfo", () => {
      const id = c2.advertise({ topic: "/PID_SETPOINT", encoding: "json", schemaName: "PidSetpoint" });
      c2.sendMessage(id, new TextEncoder().encode(JSON.stringify({ heading: 2.5 })));
      setTimeout(() => { r.refusedWithoutToken = statuses; c2.close(); }, 500);
    });
  }
  setTimeout(() => {
    const reach = (f) => { for (let i = 0; i < 16 && f !== "world"; i++) { if (!edges.has(f)) return false; f = edges.get(f); } return f === "world"; };
    r.frames = [...used].sort();
    r.unreachable = r.frames.filter((f) => !reach(f));
    r.transforms = [...edges.entries()];
    done(r);
  }, seconds * 1000);
}

// A raw client: only foxglove.sdk.v1, subscriptions without ids.
function sdk(u, seconds) {
  const r = { protocol: null, serverInfo: null, topics: [], responses: [], counts: {}, validated: 0, invalid: 0 };
  const ws = new WebSocket(u, ["foxglove.sdk.v1"]);
  const channels = new Map();
  const bySub = new Map();
  ws.on("open", () => { r.protocol = ws.protocol; });
  ws.on("message", (data, isBinary) => {
    if (!isBinary) {
      const m = JSON.parse(data.toString());
      if (m.op === "serverInfo") r.serverInfo = m;
      if (m.op === "advertise") {
        for (const ch of m.channels) channels.set(ch.id, ch);
        r.topics = [...channels.values()].map((c) => c.topic).sort();
        const want = m.channels.filter((c) => ["/HEADING", "/scene/world", "/tf"].includes(c.topic));
        if (want.length) ws.send(JSON.stringify({ op: "subscribe", subscriptions: want.map((c) => ({ channelId: c.id })) }));
      }
      if (m.op === "subscriptionResponse") {
        r.responses.push(m);
        for (const s of m.subscriptions) bySub.set(s.id, channels.get(s.channelId));
      }
      return;
    }
    const buf = Buffer.from(data);
    if (buf[0] !== 1) return;
    const ch = bySub.get(buf.readUInt32LE(1));
    if (!ch) return;
    const msg = JSON.parse(buf.subarray(13).toString());
    r.counts[ch.topic] = (r.counts[ch.topic] || 0) + 1;
    if (validatorFor(ch)(msg)) r.validated++; else r.invalid++;
  });
  setTimeout(() => done(r), seconds * 1000);
}

// Subscribes to everything, then stops reading from the socket.
function stall(u, seconds) {
  const ws = new WebSocket(u, ["foxglove.websocket.v1"]);
  let n = 0;
  ws.on("message", (data, isBinary) => {
    if (isBinary) return;
    const m = JSON.parse(data.toString());
    if (m.op !== "advertise") return;
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map((c) => ({ id: n++, channelId: c.id })) }));
    if (n > 20) setTimeout(() => ws._socket.pause(), 100);
  });
  ws.on("close", () => {});
  setTimeout(() => done({ subscribed: n }), seconds * 1000);
}

function hostile(u) {
  const r = { statuses: [], afterwards: 0, closedBig: null, binaryAfter: 0 };
  const ws = new WebSocket(u, ["foxglove.websocket.v1"]);
  let heading = null;
  ws.on("message", (data, isBinary) => {
    if (isBinary) { r.afterwards++; return; }
    const m = JSON.parse(data.toString());
    if (m.op === "status") r.statuses.push(m);
    if (m.op === "advertise" && heading === null) {
      heading = m.channels.find((c) => c.topic === "/HEADING");
      ws.send("this is not json");
      ws.send(JSON.stringify({ op: "warp", speed: 9 }));
      ws.send(JSON.stringify([1, 2, 3]));
      ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 999999 }] }));
      ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: "x", channelId: 1 }] }));
      ws.send(JSON.stringify({ op: "subscribe", subscriptions: "all" }));
      ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [42] }));
      ws.send(Buffer.from([7, 1, 2]));
      ws.send(Buffer.from([1, 0]));
      ws.send(Buffer.from([1, 5, 0, 0, 0, 123]));
      ws.send(JSON.stringify({ op: "advertise", channels: [{ id: 1, topic: "/THRUSTER_CMD", encoding: "json", schemaName: "x" }] }));
      setTimeout(() => ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 2, channelId: heading.id }] })), 300);
      // A frame over the size limit, on a connection of its own.
      const big = new WebSocket(u, ["foxglove.websocket.v1"]);
      big.on("open", () => big.send("x".repeat(1 << 20)));
      big.on("close", (code) => { r.closedBig = code; });
      big.on("error", () => {});
    }
  });
  setTimeout(() => done(r), 3000);
}

function rate(u, seconds) {
  const ws = new WebSocket(u, ["foxglove.websocket.v1"]);
  let n = 0, bytes = 0, id = 0, t0 = null;
  ws.on("message", (data, isBinary) => {
    if (isBinary) { if (t0) { n++; bytes += data.length; } return; }
    const m = JSON.parse(data.toString());
    if (m.op !== "advertise") return;
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: m.channels.map((c) => ({ id: id++, channelId: c.id })) }));
    if (!t0) setTimeout(() => { t0 = Date.now(); setTimeout(() => {
      const s = (Date.now() - t0) / 1000;
      done({ seconds: s, messages: n, per_second: n / s, bytes_per_second: bytes / s });
    }, seconds * 1000); }, 1000);
  });
}

if (mode === "live") live(url, rest[0], Number(rest[1] || 15));
else if (mode === "sdk") sdk(url, Number(rest[0] || 5));
else if (mode === "stall") stall(url, Number(rest[0] || 20));
else if (mode === "hostile") hostile(url);
else if (mode === "rate") rate(url, Number(rest[0] || 10));
else { console.error("usage: node client.js live|sdk|stall|hostile|rate URL ..."); process.exit(2); }
