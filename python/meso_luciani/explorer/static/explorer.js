// SPDX-License-Identifier: GPL-2.0-only
// MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
// MESO-LUCIANI explorer page: draws the frames the server streams, sends slider moves.
"use strict";

const PARAMS = ["K", "Z", "De", "Dv", "ambient", "gravity", "dt"];
const ZONE_COLOURS = { A1: "#9ecae1", A2: "#6baed6", A3: "#2171b5", B1: "#fdd0a2", B2: "#fd8d3c",
                       B3: "#d94801" };
const TYPE_COLOURS = ["#888888", "#4169e1", "#ffa500", "#2e8b57", "#c71585"];
const state = { params: {}, dragging: null, paused: false, frames: 0, lastFrame: null,
                map: [], sent: {} };

const canvas = document.getElementById("canvas");
const ctx = canvas.getContext("2d");
// The access token of the URL the server printed; every request but the scripts needs it.
const token = encodeURIComponent(new URLSearchParams(location.search).get("token") || "");
const ws = new WebSocket(`ws://${location.host}/ws?token=${token}`);
ws.binaryType = "arraybuffer";

function send(message) {
  if (ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(message));
}

function fromSlider(input) {
  const v = parseFloat(input.value);
  return input.dataset.scale === "log" ? Math.pow(10, v) : v;
}

function toSlider(input, value) {
  input.value = input.dataset.scale === "log" ? Math.log10(Math.max(value, 1e-12)) : value;
}

function show(name, value) {
  document.getElementById(`${name}-value`).textContent =
    Math.abs(value) >= 100 ? value.toFixed(0) : value.toPrecision(3);
}

// A slider move is sent at most every 100 ms, the last value always.
for (const name of PARAMS) {
  const input = document.getElementById(name);
  input.addEventListener("pointerdown", () => { state.dragging = name; });
  input.addEventListener("pointerup", () => { state.dragging = null; });
  input.addEventListener("input", () => {
    const value = fromSlider(input);
    show(name, value);
    const now = performance.now();
    const last = state.sent[name] || 0;
    clearTimeout(input.pending);
    if (now - last > 100) {
      state.sent[name] = now;
      send({ cmd: "set", name, value });
    } else {
      input.pending = setTimeout(() => { state.sent[name] = performance.now();
                                         send({ cmd: "set", name, value }); }, 110);
    }
  });
}

document.getElementById("scene").addEventListener("change", (e) => {
  send({ cmd: "scene", name: e.target.value });
  document.getElementById("preset").value = "";      // a scene starts with its own parameters
  document.getElementById("preset-explain").textContent = "";
});
// A preset sets K, De, Z, Dv and the ambient damping from its file, lays a floor of the same
// matter under it (where the scene has a ground) and takes the time step they need.
document.getElementById("preset").addEventListener("change", (e) => {
  if (!e.target.value) return;
  for (const name of ["K", "De", "Z", "Dv", "ambient", "dt"]) state.sent[name] = 0;
  send({ cmd: "preset", name: e.target.value });
  const chosen = (state.presets || []).find((p) => p.name === e.target.value);
  document.getElementById("preset-explain").textContent = chosen ? chosen.what : "";
});
document.getElementById("colour").addEventListener("change", (e) => {
  state.sent.colour = performance.now();
  send({ cmd: "colour", value: e.target.value });
});
document.getElementById("pause").addEventListener("click", () => {
  state.paused = !state.paused;
  send({ cmd: "pause", value: state.paused });
  document.getElementById("pause").textContent = state.paused ? "Run" : "Pause";
});
document.getElementById("step").addEventListener("click", () => send({ cmd: "step", steps: 10 }));
document.getElementById("reset").addEventListener("click", () => send({ cmd: "reset" }));
document.getElementById("safe-dt").addEventListener("click", () => send({ cmd: "safe_dt" }));
document.getElementById("record").addEventListener("click", () => {
  const stamp = new Date().toISOString().replace(/[^0-9]/g, "").slice(0, 14);
  send({ cmd: "record", frames: 100, folder: `recording-${stamp}` });
});

function colourOf(kind, value, scale) {
  if (kind === "type") return TYPE_COLOURS[Math.round(value) % TYPE_COLOURS.length];
  const t = Math.max(0, Math.min(1, value / scale));
  const r = Math.round(40 + 215 * t), g = Math.round(90 + 80 * (1 - Math.abs(2 * t - 1))),
        b = Math.round(220 * (1 - t));
  return `rgb(${r},${g},${b})`;
}

function draw(buffer) {
  const view = new DataView(buffer);
  const n = view.getUint32(4, true);
  const x = new Float32Array(buffer, 8, n), y = new Float32Array(buffer, 8 + 4 * n, n);
  const c = new Float32Array(buffer, 8 + 8 * n, n);
  const Lx = view.getFloat32(8 + 12 * n, true), Ly = view.getFloat32(12 + 12 * n, true);
  const scale = Math.min(canvas.width / Lx, canvas.height / Ly);
  ctx.fillStyle = "white";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const kind = document.getElementById("colour").value;
  let top = kind === "speed" ? 1e-9 : 6;
  if (kind === "speed") for (let i = 0; i < n; i++) top = Math.max(top, c[i]);
  // the ground (fix meso/ground at y = 0), under the particles
  const scene = (state.scenes || {})[document.getElementById("scene").value];
  if (scene && scene.ground) {
    ctx.fillStyle = "#8b5a2b";
    ctx.fillRect(0, canvas.height - Math.max(2, 0.25 * scale), Lx * scale,
                 Math.max(2, 0.25 * scale));
  }
  // discs of the particles' size, De (the distance of contact), as dump image draws them
  const radius = Math.max(1, 0.5 * (state.params.De || 1.0) * scale);
  for (let i = 0; i < n; i++) {
    ctx.fillStyle = colourOf(kind, c[i], top);
    ctx.beginPath();
    ctx.arc(x[i] * scale, canvas.height - y[i] * scale, radius, 0, 2 * Math.PI);
    ctx.fill();
  }
  state.frames += 1;
}

ws.addEventListener("message", (event) => {
  if (typeof event.data !== "string") {
    draw(event.data);
    return;
  }
  const message = JSON.parse(event.data);
  if (message.type === "hello") {
    const select = document.getElementById("scene");
    select.innerHTML = "";
    state.scenes = Object.fromEntries(message.scenes.map((s) => [s.name, s]));
    for (const s of message.scenes) {
      const option = document.createElement("option");
      option.value = s.name;
      option.textContent = s.title;
      select.appendChild(option);
    }
    select.value = message.scene;
    state.presets = message.presets || [];
    const presets = document.getElementById("preset");
    presets.replaceChildren(presets.options[0]);
    for (const p of state.presets) {
      const option = document.createElement("option");
      option.value = p.name;
      option.textContent = p.name.replace("_", " ");
      option.title = p.what;
      presets.appendChild(option);
    }
    if (message.message) showMessage(message.message.text);
  } else if (message.type === "status") {
    onStatus(message);
  } else if (message.type === "message") {
    showMessage(message.text);
  } else if (message.type === "rejected") {
    showMessage(`Not accepted: ${message.message}`);
  } else if (message.type === "ok" && message.message) {
    showMessage(message.message);
  } else if (message.type === "ok" && (message.cmd === "scene" || message.cmd === "reset")) {
    showMessage("");
  }
});

function showMessage(text) {
  document.getElementById("message").textContent = text || "";
}

function onStatus(s) {
  state.params = s.params || state.params;
  for (const name of PARAMS) {
    if (state.dragging === name || !(name in state.params)) continue;
    const input = document.getElementById(name);
    if (performance.now() - (state.sent[name] || 0) < 1000) continue;  // our own move in flight
    toSlider(input, state.params[name]);
    show(name, state.params[name]);
  }
  // the menu shows what the frames are coloured by, unless the page has just changed it
  const colour = document.getElementById("colour");
  if (s.colour && performance.now() - (state.sent.colour || 0) > 1000) colour.value = s.colour;
  const a = s.advice || {};
  document.getElementById("advice").textContent =
    `dt = ${(a.dt || 0).toPrecision(3)}, critical dt_c = ${(a.dt_c || 0).toPrecision(3)}` +
    ` (${((a.fraction || 0) * 100).toFixed(0)}% of it); advised ${(a.suggested || 0).toPrecision(3)}`;
  const heap = s.heap ? `  heap aspect ${s.heap.aspect.toFixed(3)}` : "";
  document.getElementById("status").textContent =
    `${s.scene}: ${s.atoms} particles, step ${s.steps}, ${Math.round(s.steps_per_second)} steps/s,` +
    ` ${state.fps || 0} frames/s${heap}${s.recording ? "  recording..." : ""}`;
  if (s.recorded) showMessage(`recorded ${s.frames} frames in ${s.recorded}`);
  drawMap();
}

setInterval(() => {
  state.fps = state.frames;
  state.frames = 0;
  send({ cmd: "report", fps: state.fps });
}, 1000);

// The behaviour map: the cells of examples/behaviour-map, log K across, Rs up.
const mapCanvas = document.getElementById("map");
const mapCtx = mapCanvas.getContext("2d");
fetch(`/api/map?token=${token}`).then((r) => r.json()).then((data) => {
  state.map = data.cells;
  state.mapMeasuredWith = data.measured_with || {};
  const m = state.mapMeasuredWith;
  document.getElementById("map-title").textContent =
    `Behaviour map: measured at Z ${m.Z}, De ${m.De}, ambient ${m.ambient}, gravity ${m.gravity}`;
  drawMap();
  drawZoneLegend(data.zones || {});
});

// What the codes on the map mean (Luciani 2000, Figure 13), as the classifier defines them.
function drawZoneLegend(zones) {
  const list = document.getElementById("map-zones");
  list.replaceChildren();
  for (const [zone, meaning] of Object.entries(zones)) {
    const item = document.createElement("li");
    const swatch = document.createElement("span");
    swatch.className = "swatch";
    swatch.style.background = ZONE_COLOURS[zone] || "#ccc";
    item.append(swatch, `${zone}: ${meaning}`);   // text, never HTML
    list.append(item);
  }
}

// the cells sit right of the Rs labels and above the K labels and the axis titles
const MAP_LEFT = 34, MAP_BOTTOM = 36;
function mapAxes() {
  const Ks = [...new Set(state.map.map((c) => c.K))].sort((a, b) => a - b);
  const Rss = [...new Set(state.map.map((c) => c.Rs))].sort((a, b) => a - b);
  return { Ks, Rss, w: (mapCanvas.width - MAP_LEFT) / Ks.length,
           h: (mapCanvas.height - MAP_BOTTOM) / Rss.length };
}

function label(value) {
  return value >= 100 ? value.toFixed(0) : String(Number(value.toPrecision(3)));
}

function drawMap() {
  if (!state.map.length) return;
  const { Ks, Rss, w, h } = mapAxes();
  mapCtx.clearRect(0, 0, mapCanvas.width, mapCanvas.height);
  mapCtx.font = "10px sans-serif";
  for (const cell of state.map) {
    const i = Ks.indexOf(cell.K), j = Rss.indexOf(cell.Rs);
    mapCtx.fillStyle = ZONE_COLOURS[cell.zone] || "#ccc";
    mapCtx.fillRect(MAP_LEFT + i * w, (Rss.length - 1 - j) * h, w - 1, h - 1);
    mapCtx.fillStyle = "#222";
    mapCtx.fillText(cell.zone, MAP_LEFT + i * w + 3, (Rss.length - 1 - j) * h + 12);
  }
  // the value of every column and row, and what the axes are
  mapCtx.fillStyle = "#222";
  mapCtx.textAlign = "center";
  Ks.forEach((K, i) => mapCtx.fillText(label(K), MAP_LEFT + (i + 0.5) * w,
                                       Rss.length * h + 12));
  mapCtx.fillText("K, elasticity (log scale)", MAP_LEFT + 0.5 * Ks.length * w,
                  mapCanvas.height - 6);
  mapCtx.textAlign = "right";
  Rss.forEach((Rs, j) => mapCtx.fillText(label(Rs), MAP_LEFT - 4,
                                         (Rss.length - 1 - j + 0.5) * h + 4));
  mapCtx.save();
  mapCtx.translate(9, 0.5 * Rss.length * h);
  mapCtx.rotate(-Math.PI / 2);
  mapCtx.textAlign = "center";
  mapCtx.fillText("Rs = Dv / De", 0, 0);
  mapCtx.restore();
  mapCtx.textAlign = "start";
  mapCanvas.dataset.columns = Ks.map(label).join(" ");   // the labels drawn, for tests
  mapCanvas.dataset.rows = Rss.map(label).join(" ");
  const p = state.params;
  if (p.K && p.De) {
    const logK = Math.log10(p.K), lo = Math.log10(Ks[0]), hi = Math.log10(Ks[Ks.length - 1]);
    const fi = (logK - lo) / (hi - lo) * (Ks.length - 1);
    const rs = p.Dv / p.De;
    const fj = (rs - Rss[0]) / (Rss[Rss.length - 1] - Rss[0]) * (Rss.length - 1);
    const cx = MAP_LEFT + (Math.max(-0.5, Math.min(Ks.length - 0.5, fi)) + 0.5) * w;
    const cy = (Rss.length - 1 - Math.max(-0.5, Math.min(Rss.length - 0.5, fj)) + 0.5) * h;
    mapCtx.strokeStyle = "black";
    mapCtx.lineWidth = 2;
    mapCtx.beginPath();
    mapCtx.arc(cx, cy, 6, 0, 2 * Math.PI);
    mapCtx.stroke();
  }
}

mapCanvas.addEventListener("click", (event) => {
  if (!state.map.length) return;
  const { Ks, Rss, w, h } = mapAxes();
  const rect = mapCanvas.getBoundingClientRect();
  const i = Math.floor(((event.clientX - rect.left) * mapCanvas.width / rect.width - MAP_LEFT) /
                       w);
  const j = Rss.length - 1 - Math.floor((event.clientY - rect.top) * mapCanvas.height /
                                          rect.height / h);
  if (i < 0 || i >= Ks.length || j < 0 || j >= Rss.length) return;
  // every parameter the map was measured with, its time step included
  const m = state.mapMeasuredWith || {};
  const De = m.De || state.params.De || 1.0;
  const settings = { dt: m.dt, K: Ks[i], De, Dv: Math.min(6, Rss[j] * De) };
  for (const name of ["Z", "ambient", "gravity"]) if (name in m) settings[name] = m[name];
  for (const [name, value] of Object.entries(settings)) {
    if (value === undefined) continue;
    send({ cmd: "set", name, value });
    state.sent[name] = 0;
  }
});
