// OberonSuite PSD: the page. One WebSocket to /ws brings an update about
// ten times a second (only what is new); the page keeps its own windowed
// copy and redraws its canvases at most ten times a second. No framework,
// no CDN: the field has no internet.
"use strict";

const token = new URLSearchParams(location.search).get("token") || "";
const $ = (id) => document.getElementById(id);
const RETAIN = 600; // seconds kept, the longest window

const S = {
  now: 0, series: {}, tracks: {}, sonar: { cells: 400, rows: [], sweep: null, returns: [], landmarks: [] },
  hub: null, events: [], pid: null, pidCommands: null, relative: null, gpf: null, amf: null,
  world: null, truth: null, logger: null, playback: null, link: null, canControl: false, dirty: true,
};
let ws = null, nextId = 1, updates = 0, retry = 500;

function connect() {
  const proto = location.protocol === "https:" ? "wss:" : "ws:";
  const q = token ? "?token=" + encodeURIComponent(token) : "";
  ws = new WebSocket(proto + "//" + location.host + "/ws" + q);
  document.body.dataset.ws = "connecting";
  ws.onopen = () => { retry = 500; document.body.dataset.ws = "open"; sendSpy(); };
  ws.onmessage = (ev) => {
    let m;
    try { m = JSON.parse(ev.data); } catch (e) { return; }
    try {
      if (m.type === "update") onUpdate(m);
      else if (m.type === "reply") onReply(m);
      else if (m.type === "hello") { S.canControl = !!m.can_control; S.me = m.name; showAuth(); }
    } catch (e) { noteError(m.type, e); }
  };
  ws.onclose = () => {
    document.body.dataset.ws = "closed";
    setPill($("link"), "bad", "display link lost — retrying");
    setTimeout(connect, retry);
    retry = Math.min(retry * 2, 5000);
  };
}

function send(obj) {
  obj.id = nextId++;
  if (!ws || ws.readyState !== WebSocket.OPEN) {
    showMsg(false, "not connected to the display");
    return;
  }
  ws.send(JSON.stringify(obj));
}

// ---- state -------------------------------------------------------------

function onUpdate(m) {
  updates++;
  document.body.dataset.updates = String(updates);
  if (m.reset) {
    S.series = {}; S.tracks = {}; S.events = [];
    S.sonar = { cells: 400, rows: [], sweep: null, returns: [], landmarks: [] };
  }
  if (m.now) S.now = m.now;
  S.link = m.link;
  for (const [id, pts] of Object.entries(m.series || {})) {
    const a = S.series[id] || (S.series[id] = []);
    for (const p of pts) a.push(p);
  }
  const cut = S.now - RETAIN;
  for (const a of Object.values(S.series)) {
    let k = 0;
    while (k < a.length && a[k][0] < cut) k++;
    if (k) a.splice(0, k);
  }
  for (const [id, pts] of Object.entries(m.tracks || {})) {
    const a = S.tracks[id] || (S.tracks[id] = []);
    for (const p of pts) a.push(p);
    if (a.length > 20000) a.splice(0, a.length - 20000);
  }
  const so = m.sonar;
  if (so) {
    S.sonar.cells = so.cells;
    if (so.sweep !== null && so.sweep !== undefined) S.sonar.sweep = so.sweep;
    for (const [i, bearing, maxRange, hex] of so.rows) {
      const bins = new Uint8Array(hex.length / 2);
      for (let k = 0; k < bins.length; k++) bins[k] = parseInt(hex.substr(2 * k, 2), 16);
      S.sonar.rows[i] = { bearing, maxRange, bins };
    }
    for (const r of so.returns) S.sonar.returns.push(r);
    if (S.sonar.returns.length > 600) S.sonar.returns.splice(0, S.sonar.returns.length - 600);
    // The latest turn's landmarks, whole, when they changed.
    if (so.landmarks) S.sonar.landmarks = so.landmarks;
  }
  for (const e of m.events || []) S.events.push(e);
  if (S.events.length > 200) S.events.splice(0, S.events.length - 200);
  const keys = { hub: "hub", pid: "pid", pid_commands: "pidCommands", relative: "relative", gpf: "gpf",
    amf: "amf", world: "world", truth: "truth", logger: "logger", playback: "playback" };
  for (const [k, v] of Object.entries(keys)) if (k in m) S[v] = m[k];
  if (m.hub || m.events || m.reset) renderHub();
  if (m.spy) renderSpy(m.spy);
  if ("pid" in m || "pid_commands" in m || m.reset) renderPid();
  renderHeader();
  S.dirty = true;
}

// ---- header, hub, spy, pid (DOM) ---------------------------------------

function setPill(el, cls, text) { el.className = "pill " + cls; el.textContent = text; }
function esc(s) { return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c])); }
function fmt(x, d) { return (x === null || x === undefined || !isFinite(x)) ? "—" : Number(x).toFixed(d); }
function age(sinceNs) {
  const s = Math.max(0, Date.now() / 1000 - sinceNs / 1e9);
  if (s < 120) return s.toFixed(0) + " s";
  if (s < 7200) return (s / 60).toFixed(0) + " min";
  return (s / 3600).toFixed(1) + " h";
}

function showAuth() {
  if (S.canControl) setPill($("auth"), "ok", "controls enabled");
  else setPill($("auth"), "warn", "view only: controls need the token URL");
}

function renderHeader() {
  const l = S.link;
  if (l) {
    const txt = `hub ${l.hub} · ${l.frames} frames` + (l.dropped ? ` · ${l.dropped} dropped` : "") +
      ` · ${l.browsers} viewer${l.browsers === 1 ? "" : "s"}`;
    setPill($("link"), l.connected ? (l.dropped ? "warn" : "ok") : "bad", (l.connected ? "● " : "○ ") + txt);
    if (!l.connected && l.last_error) $("link").title = l.last_error;
  }
  const p = S.pid;
  if (p) setPill($("mode"), p.mode === "off" ? "warn" : "ok", "mode " + p.mode +
    (p.mode === "helm" && p.waypoint !== null ? ` · waypoint ${p.waypoint}` : ""));
  const st = $("stopped");
  if (p && p.stopped) { st.textContent = "thrusters stopped: " + p.stopped; st.classList.remove("hidden"); }
  else st.classList.add("hidden");
  const rec = $("recorder");
  if (S.playback) {
    const b = S.playback;
    setPill(rec, b.paused ? "warn" : "ok", `playback ${fmt(b.position_s, 0)}/${fmt(b.duration_s, 0)} s ×${fmt(b.rate, 1)}`);
  } else if (S.logger) {
    const g = S.logger;
    setPill(rec, g.error ? "bad" : "ok", g.error ? "logger: " + g.error : `logging ${g.messages} msgs` + (g.drops ? `, ${g.drops} dropped` : ""));
  } else rec.classList.add("hidden");
  if (S.now) $("clock").textContent = new Date(S.now * 1000).toISOString().substr(11, 8) + " UTC";
}

function renderHub() {
  const h = S.hub;
  const body = $("hub-table").tBodies[0];
  if (h) {
    const procs = [...h.processes].sort((a, b) => a.name.localeCompare(b.name));
    body.innerHTML = procs.map((p) => {
      const subs = p.subscriptions.map((s) => esc(s.name + (s.source === "*" ? "" : "@" + s.source))).join(", ");
      return `<tr data-process="${esc(p.name)}" class="${p.name === S.me ? "me" : ""}">` +
        `<td>${esc(p.name)}${p.replay ? " <span class=dim>(replay)</span>" : ""}</td>` +
        `<td class="mono dim">${esc(p.address)}</td><td>${age(p.since)}</td>` +
        `<td class=num>${fmt(p.msgs_in_per_s, 1)}</td><td class=num>${fmt(p.msgs_out_per_s, 1)}</td>` +
        `<td class=num>${fmt(p.bytes_in_per_s / 1000, 1)}</td><td class=num>${fmt(p.bytes_out_per_s / 1000, 1)}</td>` +
        `<td class="num ${p.drops ? "drops-bad" : ""}">${p.drops}</td><td class=num>${p.queued_frames}</td>` +
        `<td class=subs>${subs || "—"}</td></tr>`;
    }).join("");
    $("hub-table").dataset.processes = procs.map((p) => p.name).join(",");
    $("hub-info").textContent = `${h.listen} · v${h.hub_version} · ${procs.length} processes · ${h.frames_routed} frames routed · up ${age(h.started)}`;
  }
  const items = [...S.events].reverse().slice(0, 60).map((e) =>
    `<li><span class=dim>${new Date(e.t * 1000).toISOString().substr(11, 8)}</span> ` +
    `<span class="${e.what}">${e.what}</span> ${esc(e.name)} <span class=dim>${esc(e.address)}${e.reason ? " — " + esc(e.reason) : ""}</span></li>`);
  const inc = (h && h.recent_incidents || []).slice(-10).reverse().map((i) =>
    `<li><span class=dim>${new Date(i.at / 1e6).toISOString().substr(11, 8)}</span> <span class=left>closed</span> ${esc(i.process)} <span class=dim>${esc(i.address)} — ${esc(i.reason)}</span></li>`);
  $("events").innerHTML = inc.concat(items).join("") || "<li class=dim>none yet</li>";
}

function renderSpy(spy) {
  const body = $("spy-table").tBodies[0];
  body.innerHTML = spy.rows.map((r) =>
    `<tr data-name="${esc(r.name)}"><td>${esc(r.name)}</td><td>${esc(r.source)}</td><td class=dim>${esc(r.dest || "*")}</td>` +
    `<td class=num>${r.count}</td><td class=num>${fmt(r.rate, 1)}</td><td class=num>${fmt(r.age, 1)}</td>` +
    `<td title="${esc(r.value)}">${esc(r.value)}</td></tr>`).join("");
  $("spy-table").dataset.rows = String(spy.rows.length);
  $("spy-info").textContent = `${spy.name} from ${spy.source}: ${spy.matched} streams` +
    (spy.matched > spy.rows.length ? ` (first ${spy.rows.length})` : "");
}

function renderPid() {
  const p = S.pid;
  for (const b of document.querySelectorAll(".mode-btn")) b.classList.toggle("active", !!p && p.mode === b.dataset.mode);
  if (p) {
    $("now-heading").textContent = `now ${fmt(p.heading_setpoint * 180 / Math.PI, 1)}°, error ${fmt(p.heading_error * 180 / Math.PI, 1)}°`;
    $("now-depth").textContent = `now ${fmt(p.depth_setpoint, 2)} m, error ${fmt(p.depth_error, 2)} m`;
    $("now-surge").textContent = `now ${fmt(p.surge_setpoint, 2)}`;
    $("pid-info").textContent = `out port ${fmt(p.output.port, 2)} stbd ${fmt(p.output.starboard, 2)} vert ${fmt(p.output.vertical, 2)}`;
  }
  const c = S.pidCommands;
  if (c) {
    const parts = [];
    if (c.setpoint) parts.push(`last PID_SETPOINT from ${c.setpoint.source}: ${JSON.stringify(c.setpoint.value)}`);
    for (const [axis, g] of Object.entries(c.gains || {})) {
      parts.push(`${axis} gains from ${g.source}: kp ${g.value.kp} ki ${g.value.ki} kd ${g.value.kd}`);
    }
    $("last-cmd").innerHTML = parts.map(esc).join("<br>");
  }
}

// ---- controls ----------------------------------------------------------

function showMsg(ok, text) {
  const el = $("control-msg");
  el.dataset.ok = String(ok);
  el.textContent = text;
}

function onReply(m) {
  if (m.ok) { if (m.message && m.message !== "pong" && !m.message.startsWith("spy")) showMsg(true, m.message); }
  else showMsg(false, m.error);
}

function numberOf(id) {
  const v = $(id).value.trim();
  return v === "" ? null : Number(v);
}

function wireControls() {
  for (const b of document.querySelectorAll(".mode-btn")) {
    b.addEventListener("click", () => send({ type: "mode", token, mode: b.dataset.mode }));
  }
  const sp = (field, input) => () => {
    const v = numberOf(input);
    if (v === null || !isFinite(v)) { showMsg(false, `type a ${field.replace("_deg", "")} first`); return; }
    send({ type: "setpoint", token, [field]: v });
  };
  $("sp-heading-send").addEventListener("click", sp("heading_deg", "sp-heading"));
  $("sp-depth-send").addEventListener("click", sp("depth", "sp-depth"));
  $("sp-surge-send").addEventListener("click", sp("surge", "sp-surge"));
  for (const [input, button] of [["sp-heading", "sp-heading-send"], ["sp-depth", "sp-depth-send"], ["sp-surge", "sp-surge-send"]]) {
    $(input).addEventListener("keydown", (e) => { if (e.key === "Enter") $(button).click(); });
  }
  $("g-send").addEventListener("click", () => {
    send({ type: "gains", token, axis: $("g-axis").value, kp: numberOf("g-kp"), ki: numberOf("g-ki"), kd: numberOf("g-kd") });
  });
  $("g-axis").addEventListener("change", fillGains);
  $("spy-apply").addEventListener("click", sendSpy);
  for (const id of ["spy-name", "spy-source"]) {
    $(id).addEventListener("keydown", (e) => { if (e.key === "Enter") sendSpy(); });
  }
  $("window").addEventListener("change", () => { S.dirty = true; });
}

function fillGains() {
  const g = S.pidCommands && S.pidCommands.gains && S.pidCommands.gains[$("g-axis").value];
  if (!g) return;
  $("g-kp").value = g.value.kp; $("g-ki").value = g.value.ki; $("g-kd").value = g.value.kd;
}

function sendSpy() {
  send({ type: "spy", name: $("spy-name").value, source: $("spy-source").value });
}

// ---- drawing -----------------------------------------------------------

const css = getComputedStyle(document.documentElement);
const C = (name) => css.getPropertyValue("--" + name).trim();

/** Sizes the canvas backing store to its CSS box; returns a 2-D context in CSS pixels. */
function ctx2d(canvas) {
  const r = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * r)), h = Math.max(1, Math.round(canvas.clientHeight * r));
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  const g = canvas.getContext("2d");
  g.setTransform(r, 0, 0, r, 0, 0);
  g.clearRect(0, 0, canvas.clientWidth, canvas.clientHeight);
  return { g, w: canvas.clientWidth, h: canvas.clientHeight };
}

function niceStep(span, n) {
  const raw = span / Math.max(1, n), p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

/** A time plot: lines over the last `win` seconds ending at S.now. */
function timePlot(canvas, lines, opts) {
  const { g, w, h } = ctx2d(canvas);
  const win = Number($("window").value), t1 = S.now, t0 = t1 - win;
  const L = 44, R = 8, T = 6, B = 18, pw = w - L - R, ph = h - T - B;
  let lo = opts.lo, hi = opts.hi;
  if (lo === undefined) {
    lo = Infinity; hi = -Infinity;
    for (const l of lines) for (const p of (S.series[l.id] || [])) if (p[0] >= t0) { lo = Math.min(lo, p[1]); hi = Math.max(hi, p[1]); }
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    const pad = Math.max(0.1, (hi - lo) * 0.1); lo -= pad; hi += pad;
  }
  const X = (t) => L + (t - t0) / win * pw;
  const Y = opts.down ? (v) => T + (v - lo) / (hi - lo) * ph : (v) => T + (hi - v) / (hi - lo) * ph;
  g.font = "10px system-ui, sans-serif"; g.fillStyle = C("dim"); g.strokeStyle = "#222a33"; g.lineWidth = 1;
  const ys = opts.step || niceStep(hi - lo, 4);
  g.textAlign = "right"; g.textBaseline = "middle";
  for (let v = Math.ceil(lo / ys) * ys; v <= hi + 1e-9; v += ys) {
    const y = Math.round(Y(v)) + 0.5;
    g.beginPath(); g.moveTo(L, y); g.lineTo(L + pw, y); g.stroke();
    g.fillText(String(+v.toFixed(2)), L - 4, y);
  }
  const xs = niceStep(win, 6);
  g.textAlign = "center"; g.textBaseline = "top";
  for (let k = 0; k * xs <= win + 1e-9; k++) {
    const x = Math.round(X(t1 - k * xs)) + 0.5;
    g.beginPath(); g.moveTo(x, T); g.lineTo(x, T + ph); g.stroke();
    g.fillText(k === 0 ? "now" : "-" + (k * xs) + " s", Math.min(Math.max(x, L + 12), L + pw - 12), T + ph + 3);
  }
  g.save(); g.beginPath(); g.rect(L, T, pw, ph); g.clip();
  let count = 0;
  for (const l of lines) {
    const pts = S.series[l.id] || [];
    g.strokeStyle = l.color; g.lineWidth = l.width || 1.6; g.setLineDash(l.dash || []);
    g.beginPath();
    let prev = null;
    for (const p of pts) {
      if (p[0] < t0 - 1) continue;
      const x = X(p[0]);
      if (prev && opts.wrap && Math.abs(p[1] - prev[1]) > opts.wrap) prev = null;
      if (!prev) g.moveTo(x, Y(p[1]));
      else if (l.stairs) { g.lineTo(x, Y(prev[1])); g.lineTo(x, Y(p[1])); }
      else g.lineTo(x, Y(p[1]));
      prev = p;
      if (l.count && p[0] >= t0) count++;
    }
    if (l.stairs && prev) g.lineTo(X(t1), Y(prev[1]));
    g.stroke();
  }
  g.restore();
  g.strokeStyle = "#30363d"; g.setLineDash([]); g.strokeRect(L + 0.5, T + 0.5, pw, ph);
  canvas.dataset.points = String(count);
}

function drawHistories() {
  timePlot($("plot-heading"), [
    { id: "heading_truth", color: C("truth"), width: 1 },
    { id: "heading_sp", color: C("sp"), dash: [6, 3], stairs: true },
    { id: "heading", color: C("meas"), count: true },
  ], { lo: -180, hi: 180, step: 90, wrap: 180 });
  timePlot($("plot-depth"), [
    { id: "depth_truth", color: C("truth"), width: 1 },
    { id: "depth_sp", color: C("sp"), dash: [6, 3], stairs: true },
    { id: "depth", color: C("meas"), count: true },
  ], { down: true });
  timePlot($("plot-thrusters"), [
    { id: "port", color: C("port"), count: true },
    { id: "starboard", color: C("stbd") },
    { id: "vertical", color: C("vert") },
  ], { lo: -1.05, hi: 1.05, step: 0.5 });
}

// Sonar colour map: black, deep blue, cyan, yellow, white.
const LUT = (() => {
  const stops = [[0, 0, 0, 0], [60, 0, 30, 110], [130, 0, 170, 200], [200, 250, 220, 40], [255, 255, 255, 255]];
  const out = new Uint8ClampedArray(256 * 3);
  for (let v = 0; v < 256; v++) {
    let k = 0; while (k < stops.length - 2 && v > stops[k + 1][0]) k++;
    const [a, b] = [stops[k], stops[k + 1]], f = (v - a[0]) / (b[0] - a[0]);
    for (let c = 0; c < 3; c++) out[v * 3 + c] = a[c + 1] + f * (b[c + 1] - a[c + 1]);
  }
  return out;
})();
// Principal returns shown for about two turns of the head, fading.
const SONAR_KEEP = 6;
let sonarMap = null; // per pixel: cell index and range fraction, rebuilt on resize

function drawSonar() {
  const canvas = $("sonar");
  const { g, w, h } = ctx2d(canvas);
  const so = S.sonar, n = so.cells;
  let maxRange = 0, filled = 0;
  for (const r of so.rows) if (r) { maxRange = Math.max(maxRange, r.maxRange); filled++; }
  canvas.dataset.rows = String(filled);
  canvas.dataset.marks = String(so.landmarks.length);
  const size = Math.floor(Math.min(w, h)), R = size / 2 - 16, cx = w / 2, cy = h / 2;
  $("sonar-info").textContent = filled ? `range ${fmt(maxRange, 0)} m · ${filled}/${n} bearings` : "no pings yet";
  if (R <= 0) return;
  const px = Math.max(1, Math.floor(2 * R));
  if (!sonarMap || sonarMap.px !== px || sonarMap.n !== n) {
    const cell = new Int16Array(px * px), frac = new Float32Array(px * px);
    for (let j = 0; j < px; j++) for (let i = 0; i < px; i++) {
      const dx = i + 0.5 - px / 2, dy = px / 2 - (j + 0.5), r = Math.hypot(dx, dy) / (px / 2);
      const k = j * px + i;
      if (r > 1) { cell[k] = -1; continue; }
      // Bearing 0 is ahead (up), positive anticlockwise (to port, left).
      let th = Math.atan2(-dx, dy); if (th < 0) th += 2 * Math.PI;
      cell[k] = Math.round(th / (2 * Math.PI) * n) % n; frac[k] = r;
    }
    sonarMap = { px, n, cell, frac, img: new ImageData(px, px) };
  }
  const { cell, frac, img } = sonarMap, d = img.data;
  for (let k = 0; k < px * px; k++) {
    const c = cell[k], o = 4 * k;
    if (c < 0) { d[o + 3] = 0; continue; }
    const row = so.rows[c];
    let v = 0;
    if (row && maxRange > 0) {
      const rng = frac[k] * maxRange;
      if (rng <= row.maxRange) v = row.bins[Math.min(row.bins.length - 1, Math.floor(rng / row.maxRange * row.bins.length))];
    }
    d[o] = LUT[v * 3]; d[o + 1] = LUT[v * 3 + 1]; d[o + 2] = LUT[v * 3 + 2]; d[o + 3] = 255;
  }
  // putImageData ignores the transform: place it in device pixels.
  const dpr = window.devicePixelRatio || 1;
  g.save(); g.setTransform(1, 0, 0, 1, 0, 0);
  const tmp = sonarMap.canvas || (sonarMap.canvas = document.createElement("canvas"));
  tmp.width = px; tmp.height = px; tmp.getContext("2d").putImageData(img, 0, 0);
  g.imageSmoothingEnabled = true;
  g.drawImage(tmp, (cx - R) * dpr, (cy - R) * dpr, 2 * R * dpr, 2 * R * dpr);
  g.restore();
  const P = (bearing, range) => [cx - Math.sin(bearing) * range / maxRange * R, cy - Math.cos(bearing) * range / maxRange * R];
  g.strokeStyle = "rgba(160,190,220,.28)"; g.fillStyle = C("dim"); g.lineWidth = 1; g.font = "10px system-ui, sans-serif";
  if (maxRange > 0) {
    const step = niceStep(maxRange, 4);
    g.textAlign = "left"; g.textBaseline = "bottom";
    for (let r = step; r <= maxRange + 1e-9; r += step) {
      g.beginPath(); g.arc(cx, cy, r / maxRange * R, 0, 2 * Math.PI); g.stroke();
      const [lx, ly] = P(-Math.PI / 4, r);
      g.fillText(r + " m", lx + 3, ly - 1);
    }
  }
  for (let a = 0; a < 8; a++) {
    const b = a * Math.PI / 4;
    g.beginPath(); g.moveTo(cx, cy); g.lineTo(cx - Math.sin(b) * R, cy - Math.cos(b) * R); g.stroke();
  }
  g.textAlign = "center"; g.textBaseline = "middle"; g.fillStyle = C("text");
  g.fillText("ahead", cx, cy - R - 8); g.fillText("port", cx - R, cy - 10); g.fillText("stbd", cx + R, cy - 10);
  if (so.sweep !== null && maxRange > 0) {
    g.strokeStyle = "rgba(120,255,160,.8)"; g.lineWidth = 1.5;
    g.beginPath(); g.moveTo(cx, cy); g.lineTo(...P(so.sweep, maxRange)); g.stroke();
  }
  if (maxRange > 0) {
    const t = S.now;
    for (const [tr, b, r] of so.returns) {
      if (t - tr > SONAR_KEEP) continue;
      const fade = Math.max(0.2, 1 - (t - tr) / SONAR_KEEP);
      g.fillStyle = `rgba(255,64,64,${fade})`;
      const [x, y] = P(b, r); g.fillRect(x - 1.5, y - 1.5, 3, 3);
    }
    g.lineWidth = 2; g.font = "bold 11px system-ui, sans-serif";
    // One turn's landmarks (the display drops the turn before's).
    for (const [, b, r, label] of so.landmarks) {
      const [x, y] = P(b, r);
      g.strokeStyle = C("lm"); g.beginPath(); g.arc(x, y, 6, 0, 2 * Math.PI); g.stroke();
      if (label >= 0) { g.fillStyle = C("lm"); g.fillText(String(label), x + 11, y - 9); }
    }
  }
  g.fillStyle = "#fff"; g.beginPath(); g.moveTo(cx, cy - 7); g.lineTo(cx - 4, cy + 5); g.lineTo(cx + 4, cy + 5); g.closePath(); g.fill();
}

/** World-to-canvas fit keeping the aspect ratio. */
function fit(w, h, box, margin) {
  const [x0, y0, x1, y1] = box, sx = (w - 2 * margin) / Math.max(1e-9, x1 - x0), sy = (h - 2 * margin) / Math.max(1e-9, y1 - y0);
  const s = Math.min(sx, sy), ox = (w - s * (x1 - x0)) / 2, oy = (h - s * (y1 - y0)) / 2;
  return { s, X: (x) => ox + (x - x0) * s, Y: (y) => h - oy - (y - y0) * s };
}

/** A 1-sigma ellipse of a row-major 2x2 covariance. */
function ellipse(g, f, x, y, cov, color) {
  const a = cov[0], b = (cov[1] + cov[2]) / 2, d = cov[3];
  const m = (a + d) / 2, r = Math.sqrt(Math.max(0, ((a - d) / 2) ** 2 + b * b));
  const l1 = Math.max(0, m + r), l2 = Math.max(0, m - r), th = 0.5 * Math.atan2(2 * b, a - d);
  g.strokeStyle = color; g.lineWidth = 1.3;
  g.beginPath();
  g.ellipse(f.X(x), f.Y(y), Math.max(0.5, Math.sqrt(l1) * f.s), Math.max(0.5, Math.sqrt(l2) * f.s), -th, 0, 2 * Math.PI);
  g.stroke();
}

function grid(g, f, box, step) {
  g.strokeStyle = "#1c232c"; g.lineWidth = 1; g.fillStyle = C("dim"); g.font = "10px system-ui, sans-serif";
  for (let x = Math.ceil(box[0] / step) * step; x <= box[2]; x += step) {
    g.beginPath(); g.moveTo(f.X(x), f.Y(box[1])); g.lineTo(f.X(x), f.Y(box[3])); g.stroke();
  }
  for (let y = Math.ceil(box[1] / step) * step; y <= box[3]; y += step) {
    g.beginPath(); g.moveTo(f.X(box[0]), f.Y(y)); g.lineTo(f.X(box[2]), f.Y(y)); g.stroke();
  }
}

function drawMap() {
  const canvas = $("map");
  const { g, w, h } = ctx2d(canvas);
  const world = S.world;
  let box;
  if (world && world.pool_length > 0) box = [0, 0, world.pool_length, world.pool_width];
  else {
    box = [Infinity, Infinity, -Infinity, -Infinity];
    const add = (x, y) => { box[0] = Math.min(box[0], x); box[1] = Math.min(box[1], y); box[2] = Math.max(box[2], x); box[3] = Math.max(box[3], y); };
    for (const t of Object.values(S.tracks)) for (const p of t) add(p[0], p[1]);
    for (const m of [S.gpf, S.amf]) if (m) for (const l of m.landmarks) add(l.x, l.y);
    if (!isFinite(box[0])) box = [0, 0, 10, 10];
    box = [box[0] - 2, box[1] - 2, box[2] + 2, box[3] + 2];
  }
  const f = fit(w, h, box, 22);
  grid(g, f, box, niceStep(Math.max(box[2] - box[0], box[3] - box[1]), 10));
  g.strokeStyle = "#6e7681"; g.lineWidth = 1.5;
  if (world) g.strokeRect(f.X(0), f.Y(world.pool_width), world.pool_length * f.s, world.pool_width * f.s);
  g.fillStyle = C("dim"); g.textAlign = "left"; g.textBaseline = "top";
  g.fillText(`${fmt(box[2] - box[0], 0)} m × ${fmt(box[3] - box[1], 0)} m`, f.X(box[0]) + 4, f.Y(box[3]) + 3);
  const line = (pts, color, width, dots) => {
    if (!pts || !pts.length) return;
    g.strokeStyle = color; g.fillStyle = color; g.lineWidth = width;
    if (dots) { for (const p of pts) g.fillRect(f.X(p[0]) - 1, f.Y(p[1]) - 1, 2, 2); return; }
    g.beginPath(); pts.forEach((p, k) => (k ? g.lineTo : g.moveTo).call(g, f.X(p[0]), f.Y(p[1]))); g.stroke();
  };
  line(S.tracks.truth, C("truth"), 1.2);
  line(S.tracks.amf, C("amf"), 1.4);
  line(S.tracks.gpf, C("gpf"), 1, true);
  g.font = "bold 11px system-ui, sans-serif"; g.textBaseline = "middle";
  if (world) for (const l of world.landmarks) {
    g.strokeStyle = "#e6edf3"; g.lineWidth = 1.2;
    g.strokeRect(f.X(l.x) - 4, f.Y(l.y) - 4, 8, 8);
    g.fillStyle = "#e6edf3"; g.fillText(String(l.id), f.X(l.x) + 8, f.Y(l.y) - 9);
  }
  let n = 0;
  for (const [m, color] of [[S.gpf, C("gpf")], [S.amf, C("amf")]]) {
    if (!m) continue;
    for (const l of m.landmarks) {
      n++;
      g.fillStyle = color; g.fillRect(f.X(l.x) - 2, f.Y(l.y) - 2, 4, 4);
      ellipse(g, f, l.x, l.y, l.cov, color);
    }
  }
  canvas.dataset.landmarks = String(n);
  for (const [id, color] of [["gpf", C("gpf")], ["amf", C("amf")]]) {
    const t = S.tracks[id];
    if (t && t.length) { const p = t[t.length - 1]; g.fillStyle = color; g.beginPath(); g.arc(f.X(p[0]), f.Y(p[1]), 3, 0, 2 * Math.PI); g.fill(); }
  }
  if (S.truth) {
    const { x, y, psi } = S.truth, X = f.X(x), Y = f.Y(y), c = Math.cos(psi), s = Math.sin(psi);
    g.fillStyle = "#ffffff"; g.beginPath();
    g.moveTo(X + 10 * c, Y - 10 * s); g.lineTo(X - 6 * c - 5 * s, Y + 6 * s - 5 * c); g.lineTo(X - 6 * c + 5 * s, Y + 6 * s + 5 * c);
    g.closePath(); g.fill();
  }
  const parts = [];
  if (S.gpf) parts.push(`GPF ${S.gpf.landmarks.length} landmarks`);
  if (S.amf) parts.push(`AMF ${S.amf.landmarks.length}`);
  if (S.truth) parts.push(`vehicle (${fmt(S.truth.x, 1)}, ${fmt(S.truth.y, 1)}) ψ ${fmt(S.truth.psi * 180 / Math.PI, 0)}°`);
  $("map-info").textContent = parts.join(" · ") || "no map yet";
}

function drawRelative() {
  const canvas = $("relmap");
  const { g, w, h } = ctx2d(canvas);
  const rel = S.relative;
  canvas.dataset.states = String(rel ? rel.unconstrained.length : 0);
  if (!rel || (!rel.unconstrained.length && !rel.constrained.length)) {
    $("rel-info").textContent = "no relative map yet";
    g.fillStyle = C("dim"); g.textAlign = "center"; g.fillText("waiting for MAP_RELATIVE", w / 2, h / 2);
    return;
  }
  let box = [0, 0, 0, 0];
  for (const s of rel.unconstrained.concat(rel.constrained)) {
    box = [Math.min(box[0], s.estimate[0]), Math.min(box[1], s.estimate[1]), Math.max(box[2], s.estimate[0]), Math.max(box[3], s.estimate[1])];
  }
  box = [box[0] - 1, box[1] - 1, box[2] + 1, box[3] + 1];
  const f = fit(w, h, box, 18);
  grid(g, f, box, niceStep(Math.max(box[2] - box[0], box[3] - box[1]), 8));
  g.strokeStyle = "#6e7681"; g.beginPath(); g.moveTo(f.X(0) - 6, f.Y(0)); g.lineTo(f.X(0) + 6, f.Y(0));
  g.moveTo(f.X(0), f.Y(0) - 6); g.lineTo(f.X(0), f.Y(0) + 6); g.stroke();
  g.font = "10px system-ui, sans-serif"; g.textBaseline = "middle"; g.textAlign = "left";
  for (const [list, color] of [[rel.unconstrained, C("unc")], [rel.constrained, C("con")]]) {
    for (const s of list) {
      const [x, y] = s.estimate;
      g.fillStyle = color; g.fillRect(f.X(x) - 2, f.Y(y) - 2, 4, 4);
      ellipse(g, f, x, y, s.cov, color);
    }
  }
  g.fillStyle = C("dim");
  for (const s of rel.constrained.length ? rel.constrained : rel.unconstrained) g.fillText(`${s.i}-${s.j}`, f.X(s.estimate[0]) + 6, f.Y(s.estimate[1]) - 7);
  $("rel-info").textContent = `p_r(i,j) = x_j − x_i · ${rel.unconstrained.length} states · ${rel.loops_used} loops`;
}

// Script errors are counted on <body data-errors> (the browser test reads it)
// and the last one kept in its title, so that a broken panel is noticed.
function noteError(what, e) {
  console.error(what, e);
  document.body.dataset.errors = String(Number(document.body.dataset.errors || 0) + 1);
  document.body.dataset.lastError = what + ": " + (e && e.message || e);
}
window.addEventListener("error", (ev) => noteError("script", ev.error || ev.message));

function render() {
  if (!S.dirty) return;
  S.dirty = false;
  for (const draw of [drawHistories, drawSonar, drawMap, drawRelative]) {
    try { draw(); } catch (e) { noteError(draw.name, e); }
  }
}

wireControls();
showAuth();
connect();
setInterval(render, 100);
window.addEventListener("resize", () => { S.dirty = true; });
