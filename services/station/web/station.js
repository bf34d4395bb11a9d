// motioncue-station's page: the state every 250 ms, the cues streamed (server-sent events, at
// most 30 a second) into plots of the last 20 s redrawn at 10 Hz, every command a POST whose
// answer (accepted, or the reason it was refused) is shown.
"use strict";

const SPAN_S = 20;
let limits = null, state = null, alarmAcked = "";
const $ = (id) => document.getElementById(id);
// Text from the wire (names, reasons, history) goes into HTML escaped: another participant on the
// bus wrote it.
const esc = (t) => String(t).replace(/[&<>"']/g, (c) =>
    ({"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;"})[c]);

history.replaceState(null, "", "/");  // the token stays in the cookie, not in the address bar

async function post(path, body) {
  const r = await fetch(path, {method: "POST", headers: {"Content-Type": "application/json"},
                               body: JSON.stringify(body), credentials: "same-origin"});
  let j = {};
  try { j = await r.json(); } catch (e) { /* no body */ }
  const text = r.ok ? "done" : (j.reason || j.error || ("HTTP " + r.status));
  $("answer").textContent = path.replace("/api/", "") + ": " + text;
  $("answer").className = r.ok ? "" : "refused";
  return r.ok;
}

// The console's words and colours for the mode.
function modeView(s) {
  const p = s.platform;
  if (!p) return ["MOTION ? (NO PLATFORM)", "unknown"];
  if (p.emergency_stop) return ["EMERGENCY STOP (" + p.mode + ")", "estop"];
  const cls = {ENGAGED: "engaged", PARKED: "parked", FAULT: "fault"}[p.mode] || "moving";
  return ["MOTION " + p.mode, cls];
}

let beeping = null;
function beep() {
  try {
    const a = new (window.AudioContext || window.webkitAudioContext)();
    const o = a.createOscillator(); o.frequency.value = 880; o.connect(a.destination);
    o.start(); o.stop(a.currentTime + 0.2);
  } catch (e) { /* no audio */ }
}

function showState(s) {
  state = s;
  if (s.limits) limits = s.limits;
  const [text, cls] = modeView(s);
  $("mode").textContent = text;
  $("mode").className = "mode " + cls;
  $("fault").textContent = s.platform && s.platform.fault ? s.platform.fault : "";
  const items = [];
  const age = (x) => x && x.age_s >= 2 ? " <span class=stale>(silent " + Math.round(x.age_s) + " s)</span>" : "";
  if (s.supervisor) items.push("set " + esc(s.supervisor.set) + " | pilot " + esc(s.supervisor.pilot) + age(s.supervisor));
  if (s.washout && s.washout.rate_limiting) items.push("<span class=ramping>RATE LIMITING</span>");
  if (s.flight) items.push("flight " + esc(s.flight.scenario) + (s.flight.frozen ? " FROZEN" : "") + age(s.flight));
  if (s.unseen) items.push("<span class=stale>CANNOT SEE " + esc(s.unseen) + "</span>");
  $("items").innerHTML = items.join(" ");
  let alarm = "";
  if (!s.platform) alarm = "platform lost";
  else if (s.platform.mode === "FAULT") alarm = "base FAULT: " + s.platform.fault;
  else if (s.platform.age_s >= 2) alarm = "platform silent";
  if (alarm && alarm !== alarmAcked) {
    $("alarm").hidden = false; $("alarm-text").textContent = alarm;
    if (!beeping) beeping = setInterval(beep, 1000);
  } else {
    $("alarm").hidden = true;
    if (beeping) { clearInterval(beeping); beeping = null; }
  }
  if (!alarm) alarmAcked = "";
}

async function pollState() {
  try {
    const r = await fetch("/api/state", {credentials: "same-origin"});
    if (r.ok) showState(await r.json());
  } catch (e) { /* the next poll */ }
}

// Plots: one ring of samples, the graphs redrawn from it at 10 Hz.
const samples = [];
function graph(id, labels, title, range) {
  return new Dygraph($(id), [[0].concat(labels.map(() => 0))], {
    labels: ["t"].concat(labels), title: title, legend: "never", valueRange: range || null,
    colors: labels.length === 3 ? ["#999", "#1f5fbf", "#e07000"] : null, strokeWidth: 1.5,
    titleHeight: 18, axisLabelFontSize: 10, animatedZooms: false});
}
const axes = ["x", "y", "z"];
const cueGraphs = [];
["fx", "fy", "fz"].forEach((n, i) => cueGraphs.push(
    [graph("p-" + n, ["aircraft", "commanded", "achieved"], "f" + axes[i] + " (m/s²)"), "f", i]));
["p", "q", "r"].forEach((n, i) => cueGraphs.push(
    [graph("p-" + n, ["aircraft", "commanded", "achieved"], n + " (rad/s)"), "w", i]));
let lenGraph = null, poseGraphs = null;

function makeLimitGraphs() {
  lenGraph = graph("p-len", ["1", "2", "3", "4", "5", "6"], "lengths (m)",
                   [limits.min_length, limits.max_length]);
  const names = ["surge (m)", "sway (m)", "heave (m)", "roll (rad)", "pitch (rad)", "yaw (rad)"];
  const ids = ["x", "y", "z", "roll", "pitch", "yaw"];
  poseGraphs = ids.map((id, i) => {
    const r = limits.reach[i];
    const g = new Dygraph($("p-" + id), [[0, 0, 0, r[0], r[1]]], {
      labels: ["t", "commanded", "achieved", "limit-", "limit+"], title: names[i],
      legend: "never", colors: ["#1f5fbf", "#e07000", "#c00", "#c00"], strokeWidth: 1.5,
      titleHeight: 18, axisLabelFontSize: 10,
      series: {"limit-": {strokePattern: [4, 4]}, "limit+": {strokePattern: [4, 4]}}});
    return g;
  });
}

function redraw() {
  if (samples.length < 2) return;
  const t0 = samples[samples.length - 1].wall;
  const rows = samples.filter((s) => t0 - s.wall <= SPAN_S);
  // A part not heard from yet (null) is drawn as a gap.
  const at = (part, key, i) => part ? part[key][i] : null;
  for (const [g, key, i] of cueGraphs)
    g.updateOptions({file: rows.map((s) => [s.wall - t0, at(s.aircraft, key, i),
                                             at(s.simulator, key, i), at(s.achieved, key, i)])});
  if (!limits) return;
  if (!lenGraph) makeLimitGraphs();
  lenGraph.updateOptions({file: rows.map((s) => [(s.wall - t0)].concat(
      s.platform ? s.platform.measured : [null, null, null, null, null, null]))});
  const cmd = (s, i) => i < 3 ? at(s.simulator, "position", i) : at(s.simulator, "attitude", i - 3);
  const got = (s, i) => i < 3 ? at(s.platform, "position", i) : at(s.platform, "attitude", i - 3);
  poseGraphs.forEach((g, i) => g.updateOptions({file: rows.map((s) => [
      s.wall - t0, cmd(s, i), got(s, i), limits.reach[i][0], limits.reach[i][1]])}));
}

function stream() {
  const es = new EventSource("/api/stream");
  es.onmessage = (m) => {
    const s = JSON.parse(m.data);
    s.wall = performance.now() / 1000;
    samples.push(s);
    while (samples.length > 0 && s.wall - samples[0].wall > SPAN_S) samples.shift();
  };
  es.onerror = () => { es.close(); setTimeout(stream, 1000); };
}

async function loadParams() {
  const r = await fetch("/api/params", {credentials: "same-origin"});
  if (!r.ok) return;
  const params = await r.json();
  let html = "<table><tr><th>name</th><th>value</th><th>unit</th><th>effective</th><th></th></tr>";
  for (const p of params)
    html += `<tr title="${esc(p.description)}"><td>${esc(p.name)}</td><td><input data-name="${esc(p.name)}" ` +
            `data-min="${p.min}" data-max="${p.max}" value="${p.target ?? ""}"></td>` +
            `<td>${esc(p.unit)}</td><td>${p.effective ?? ""}</td><td><button data-set="${esc(p.name)}">set</button></td></tr>`;
  $("params").innerHTML = html + "</table>";
  $("params").querySelectorAll("button[data-set]").forEach((b) => b.onclick = () => {
    const input = $("params").querySelector(`input[data-name="${b.dataset.set}"]`);
    const v = Number(input.value), lo = Number(input.dataset.min), hi = Number(input.dataset.max);
    if (!Number.isFinite(v) || v < lo || v > hi) {  // the schema's bounds, before sending
      $("answer").textContent = `${b.dataset.set}: ${input.value} is outside [${lo}, ${hi}]`;
      $("answer").className = "refused";
      return;
    }
    post("/api/params", {set: {[b.dataset.set]: v}});
  });
}

async function loadHistory() {
  const r = await fetch("/api/history", {credentials: "same-origin"});
  if (!r.ok) return;
  $("history").innerHTML = (await r.json()).map((c) =>
      `<li>${new Date(c.wall_time_ns / 1e6).toLocaleTimeString()} ${esc(c.what)} by ${esc(c.who)} ` +
      `(says ${esc(c.source)})</li>`).join("");
}

function emergencyStop() { post("/api/motion", {command: "emergency_stop"}); }
$("estop").onclick = emergencyStop;
document.addEventListener("keydown", (e) => { if (e.key === "Escape") { e.preventDefault(); emergencyStop(); } });
$("engage").onclick = () => { if (confirm("Engage the motion base?")) post("/api/motion", {command: "engage"}); };
$("park").onclick = () => post("/api/motion", {command: "park"});
$("reset").onclick = () => post("/api/motion", {command: "reset"});
$("freeze").onclick = () => post("/api/flight", {command: "freeze"});
$("resume").onclick = () => post("/api/flight", {command: "resume"});
$("fly").onclick = () => post("/api/flight", {command: "scenario", scenario: $("scenario").value});
$("load").onclick = () => post("/api/params", {load: $("set-name").value});
$("store").onclick = async () => {
  const body = {store: $("store-name").value};
  if ($("replace").checked) body.replace = true;
  if (await post("/api/params", body)) loadSets();
};
async function loadSets() {  // the names a load can take, offered as the field's choices
  const r = await fetch("/api/sets", {credentials: "same-origin"});
  if (!r.ok) return;
  const sets = await r.json();
  $("sets").innerHTML = sets.stored.concat(sets.shipped).map((n) => `<option value="${esc(n)}">`).join("");
}
$("pilot").onclick = () => post("/api/params", {pilot: $("pilot-name").value});
$("ack").onclick = () => { alarmAcked = $("alarm-text").textContent; $("alarm").hidden = true;
                           if (beeping) { clearInterval(beeping); beeping = null; } };
$("params-box").ontoggle = loadParams;
$("history-box").ontoggle = loadHistory;

// The plots take their new width when the window (a tablet turned) changes size.
window.addEventListener("resize", () => {
  for (const [g] of cueGraphs) g.resize();
  if (lenGraph) lenGraph.resize();
  if (poseGraphs) poseGraphs.forEach((g) => g.resize());
});

pollState();
loadSets();
setInterval(pollState, 250);
setInterval(redraw, 100);
stream();
