// wtsim operator view: live run (websocket /ws) or finished run (/api/at with a slider).
"use strict";
const token = new URLSearchParams(location.search).get("token");
let meta = null, idx = {}, T = [], V = [], latest = null, latestT = 0, events = [], ws = null, msgId = 0;
let dirty = false;

const CHARTS = [
  ["Wind [m/s]", ["Wind1VelX"]],
  ["Rotor / generator speed [rpm]", ["RotSpeed", "GenSpeed"], true],
  ["Power [kW]", ["GenPwr"]],
  ["Pitch [deg]", ["BldPitch1", "BldPitch2", "BldPitch3"]],
  ["Generator torque [kN-m]", ["GenTq"]],
  ["Rotor thrust [kN]", ["RotThrust"]],
  ["Tower-top acceleration [m/s^2]", ["YawBrTAxp", "YawBrTAyp"]],
  ["Temperatures [degC]", ["GbxOilT", "GbxMeshT", "GenStatT1", "GenWatT", "NacT"]],
  ["Pressures [bar]", ["GbxOilP", "HSSBrP", "YawBrP", "GenWatP"]],
  ["Pump motor currents [A]", ["GbxPmpI", "GenPmpI", "YawPmpI", "HSSPmpI"]],
  ["Grid voltage [pu] / DC link [V]", ["GridV", "Udc"], true],
];
let charts = [];

function $(id) { return document.getElementById(id); }
function val(key) { const i = idx[key]; return (latest && i !== undefined) ? latest[i] : undefined; }
function fmt(v) { return (v === undefined || v === null) ? "-" : (Math.abs(v) >= 1e4 ? v.toFixed(0) : +v.toPrecision(6)); }

function setup(m) {
  meta = m; idx = {}; m.keys.forEach((k, i) => idx[k] = i);
  document.body.className = m.mode + (m.realtime ? " realtime" : "");
  $("what").textContent = `${m.turbine || ""} · ${m.controller || ""}` + (m.mode === "view" ? ` · ${m.folder}` : "");
  $("mode").textContent = m.mode === "view" ? "run viewer" : "live operator view";
  charts = CHARTS.map(([title, keys, y2]) => [title, keys.filter(k => k in idx), y2]).filter(c => c[1].length);
  const box = $("charts"); box.innerHTML = "";
  charts.forEach((c, n) => { const d = document.createElement("div"); d.className = "chart"; d.id = "chart" + n;
    d.dataset.keys = c[1].join(","); box.appendChild(d); });
  const vt = $("values"); vt.innerHTML = ""; const it = $("io"); it.innerHTML = "";
  m.keys.forEach((k, i) => {
    const tr = document.createElement("tr");
    tr.innerHTML = `<td>${k}</td><td class="val" data-key="${k}" id="v-${k}">-</td><td>${m.units[i] || ""}</td>`;
    (m.groups[i] === "io" ? it : vt).appendChild(tr);
  });
  if (m.mode === "live") setupControls(m);
  else setupViewer(m);
}

function setupControls(m) {
  const kind = $("fault-kind"); kind.innerHTML = m.fault_kinds.map(k => `<option value="${k}">${k}</option>`).join("");
  $("fault-signal").innerHTML = m.sensor_signals.map(k => `<option value="${k}">${k}</option>`).join("");
  const upd = () => {
    const k = kind.value, dev = m.fault_devices[k] || [];
    $("fault-device").innerHTML = dev.map(d => `<option value="${d}">${d}</option>`).join("");
    $("l-device").style.display = dev.length ? "" : "none";
    $("l-blade").style.display = k.startsWith("pitch_") ? "" : "none";
    $("l-signal").style.display = $("l-element").style.display = k.startsWith("sensor_") ? "" : "none";
    $("l-value").style.display = ["pitch_runaway", "sensor_offset", "sensor_noise", "filter_pollution"].includes(k) ? "" : "none";
  };
  kind.onchange = upd; upd();
  document.querySelectorAll("button[data-cmd]").forEach(b => b.onclick = () => send({cmd: b.dataset.cmd}));
  $("speed").onchange = () => send({cmd: "speed", value: $("speed").value});
  $("btn-wind-mean").onclick = () => send({cmd: "wind", wind: {mean: parseFloat($("wind-mean").value)}});
  $("btn-gust").onclick = () => send({cmd: "wind", wind: {gust: parseFloat($("wind-gust").value)}});
  $("btn-turb-on").onclick = () => send({cmd: "wind", wind: {turbulence: true}});
  $("btn-turb-off").onclick = () => send({cmd: "wind", wind: {turbulence: false}});
  $("btn-yaw").onclick = () => send({cmd: "yaw", value: parseFloat($("yaw-target").value)});
  $("btn-yaw-auto").onclick = () => send({cmd: "yaw_auto"});
  $("yaw-row").style.display = m.yaw ? "" : "none";
  $("btn-yaw-auto").style.display = m.yaw === "drive" ? "" : "none";
  $("yaw-kind").textContent = m.yaw === "drive" ? "(the yaw drives)" : "(no yaw drive: ideal yaw)";
  $("btn-fault").onclick = () => {
    const k = kind.value, f = {kind: k};
    if (k.startsWith("pitch_")) f.blade = parseInt($("fault-blade").value);
    if (k.startsWith("sensor_")) { f.signal = $("fault-signal").value; f.element = parseInt($("fault-element").value); }
    if ((m.fault_devices[k] || []).length) f.device = $("fault-device").value;
    if ($("l-value").style.display === "") f.value = parseFloat($("fault-value").value);
    send({cmd: "fault", fault: f});
  };
}

function send(msg) {
  if (!ws || ws.readyState !== 1) { reply({ok: false, message: "not connected"}); return; }
  msg.id = ++msgId; if (token) msg.token = token;
  ws.send(JSON.stringify(msg));
}
function reply(r) { const e = $("reply"); e.textContent = r.message; e.className = "reply" + (r.ok ? "" : " bad"); }

function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onopen = () => { $("conn").textContent = "connected"; $("conn").className = "badge on"; };
  ws.onclose = () => { $("conn").textContent = "disconnected (run ended?)"; $("conn").className = "badge off"; };
  ws.onmessage = ev => {
    const m = JSON.parse(ev.data);
    if (m.type === "meta") setup(m);
    else if (m.type === "samples") {
      for (let i = 0; i < m.t.length; i++) { T.push(m.t[i]); V.push(m.v[i]); }
      latest = V[V.length - 1]; latestT = T[T.length - 1];
      const keep = 600.0;
      let cut = 0; while (cut < T.length && T[cut] < latestT - keep) cut++;
      if (cut > 0) { T.splice(0, cut); V.splice(0, cut); }
      dirty = true;
    }
    else if (m.type === "reply") reply(m);
    else if (m.type === "events") { events = m.events; renderEvents(); }
    else if (m.type === "status") status(m);
  };
}

function status(s) {
  let txt = s.status === "running" ? (s.paused ? "paused" : (s.realtime ? "real time" : `speed ${s.speed === "max" ? "max" : s.speed + "x"}`)) : s.status;
  $("runstatus").textContent = txt;
  if (s.lateness_p99_ms !== undefined)
    $("lateness").textContent = `lateness ${s.lateness_ms.toFixed(3)} ms (p99 ${s.lateness_p99_ms.toFixed(3)} ms), overruns ${s.overruns}`;
  const acts = (s.actions || []).map(a => ({t: a.t, kind: "operator", text: "operator: " + a.detail}));
  window._actions = acts; renderEvents();
}

function renderEvents() {
  const all = events.concat(window._actions || []).sort((a, b) => a.t - b.t);
  $("events").innerHTML = all.map(e => `<li class="${e.kind.split(" ")[0]}" data-code="${e.code ?? ""}">` +
    `${e.t.toFixed(2)} s  ${e.text}</li>`).join("");
}

function renderValues() {
  if (!latest) return;
  $("simtime").textContent = latestT.toFixed(2);
  const st = val("SupState"), tr = val("SupTrip");
  if (st !== undefined) { const s = Math.round(st); $("state").textContent = meta.states[s] || s; $("state").className = "badge s" + s; $("state").dataset.code = s; }
  if (tr !== undefined) { const c = Math.round(tr); $("trip").textContent = c ? `${c}: ${meta.trips[c] || "?"}` : "none";
    $("trip").className = "badge" + (c ? " tripped" : ""); $("trip").dataset.code = c; }
  meta.keys.forEach((k, i) => { const e = $("v-" + k); if (e) { e.textContent = fmt(latest[i]); e.dataset.value = latest[i]; } });
  // schematic
  const az = val("Azimuth") || 0, yaw = val("NacYaw") || 0;
  const wdir = val("WindDir") !== undefined ? val("WindDir") : (meta.wind_direction_deg || 0);
  let g = "";
  for (let b = 0; b < 3; b++) {
    const p = val("BldPitch" + (b + 1)) || 0, w = 3 + 9 * Math.abs(Math.cos(p * Math.PI / 180));
    g += `<g transform="rotate(${az + 120 * b})"><line x1="0" y1="0" x2="0" y2="-85" class="blade" stroke-width="${w.toFixed(1)}"></line>` +
      `<text x="4" y="-60" class="small">${p.toFixed(1)}°</text></g>`;
  }
  $("rotor").innerHTML = g;
  $("nacelle").setAttribute("transform", `rotate(${yaw})`);
  $("windarrow").setAttribute("transform", `rotate(${wdir})`);
  $("az-t").textContent = `${(((az % 360) + 360) % 360).toFixed(0)}°`;
  $("yaw-t").textContent = `${yaw.toFixed(1)}°`; $("wdir-t").textContent = `${wdir.toFixed(1)}°`;
}

function renderCharts() {
  if (!T.length) return;
  const win = parseFloat($("window").value), t1 = T[T.length - 1], t0 = t1 - win;
  let i0 = 0; while (i0 < T.length && T[i0] < t0) i0++;
  const n = T.length - i0, step = Math.max(1, Math.floor(n / 400));
  const ii = []; for (let i = T.length - 1; i >= i0; i -= step) ii.push(i); ii.reverse();
  const tt = ii.map(i => T[i]);
  charts.forEach(([title, keys, y2], c) => {
    const traces = keys.map((k, j) => ({x: tt, y: ii.map(i => V[i][idx[k]]), name: k, mode: "lines",
      type: "scatter", line: {width: 1.5}, yaxis: (y2 && j === 1) ? "y2" : "y"}));
    const layout = {title: {text: title, font: {size: 12}}, margin: {l: 45, r: y2 ? 45 : 10, t: 24, b: 24},
      xaxis: {range: [Math.max(t0, meta.t0 || 0), t1]}, showlegend: keys.length > 1,
      legend: {orientation: "h", y: -0.25, font: {size: 9}}, uirevision: "keep"};
    if (y2) layout.yaxis2 = {overlaying: "y", side: "right"};
    Plotly.react("chart" + c, traces, layout, {displayModeBar: false, staticPlot: true});
  });
}

function setupViewer(m) {
  events = m.events || []; renderEvents();
  const s = $("slider"); s.min = m.t0; s.max = m.tmax; s.step = m.dt || 0.01; s.value = m.tmax;
  let pending = null;
  const go = () => {
    const t = parseFloat(s.value); $("slider-t").textContent = t.toFixed(2);
    fetch(`/api/at?t=${t}&window=${$("window").value}`).then(r => r.json()).then(d => {
      T = d.trend.t; V = d.trend.v; latest = d.values; latestT = d.t; $("slider-t").textContent = d.t.toFixed(2);
      $("slider").dataset.row = d.row; events = d.events; renderEvents(); renderValues(); renderCharts();
      document.body.dataset.shownT = d.t;
    });
  };
  s.oninput = () => { clearTimeout(pending); pending = setTimeout(go, 60); };
  $("window").onchange = go;
  window.wtsimSeek = t => { s.value = t; go(); };
  go();
}

async function main() {
  const m = await (await fetch("/api/meta")).json();
  if (m.mode === "view") { setup(m); }
  else { connect(); setInterval(renderValues, 100);
         setInterval(() => { if (dirty) { dirty = false; renderCharts(); } }, 1000); }
}
main();
