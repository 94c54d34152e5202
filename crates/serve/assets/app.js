// The explorer's page: the state is the request the server reads (`view::Request`), kept in the
// URL's hash so a link reproduces a view (an uploaded file too: compressed into the hash, up to a
// size); every change asks the server for the whole view again and redraws it.
"use strict";

const $ = (id) => document.getElementById(id);
let state = {
  model: "whipple", params: "benchmark", rider: "", tyre: "", set: {},
  speeds: [0, 10, 201], speed: 5, y_range: null, form: "moore",
  response: "impulse", input: "", centres: true, ellipses: true, stable_band: true,
  control_input: "steer", control_rule: "published",
};
const DEFAULTS = { ...state };
// The hash's key of each plain field of the state.
const KEYS = ["model", "params", "rider", "tyre", "form", "response", "input", "control_input", "control_rule"];
const FLAGS = ["centres", "ellipses", "stable_band"];
let uploads = { bicycle_file: null, rider_file: null };
let last = null;
// The longest compressed upload kept in the link (characters of base64).
const LINK_LIMIT = 200000;

// A text compressed (deflate) as base64url, and back: an upload in the link.
async function pack(text) {
  const stream = new Blob([text]).stream().pipeThrough(new CompressionStream("deflate-raw"));
  const bytes = new Uint8Array(await new Response(stream).arrayBuffer());
  let binary = "";
  for (const b of bytes) binary += String.fromCharCode(b);
  return btoa(binary).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

async function unpack(data) {
  const bytes = Uint8Array.from(atob(data.replace(/-/g, "+").replace(/_/g, "/")), (c) => c.charCodeAt(0));
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate-raw"));
  return new Response(stream).text();
}

async function fromHash() {
  const h = new URLSearchParams(location.hash.slice(1));
  for (const k of KEYS) if (h.has(k)) state[k] = h.get(k);
  for (const k of FLAGS) if (h.has(k)) state[k] = h.get(k) === "1";
  if (h.has("speeds")) state.speeds = h.get("speeds").split(":").map(Number);
  if (h.has("speed")) state.speed = Number(h.get("speed"));
  if (h.has("y")) state.y_range = h.get("y").split(":").map(Number);
  state.set = {};
  for (const [k, v] of h.entries()) if (k.startsWith("set.")) state.set[k.slice(4)] = Number(v);
  for (const id of Object.keys(uploads)) {
    if (!h.has(id) || !h.has(id + ".z")) continue;
    try {
      const packed = h.get(id + ".z");
      uploads[id] = { name: h.get(id), text: await unpack(packed), packed };
    } catch (e) {
      $("err-" + id).textContent = `the link's file \`${h.get(id)}\` cannot be read back (${e.message})`;
    }
  }
}

function toHash() {
  const h = new URLSearchParams();
  h.set("model", state.model);
  h.set("params", state.params);
  for (const k of KEYS.slice(2)) if (state[k] && state[k] !== DEFAULTS[k]) h.set(k, state[k]);
  for (const k of FLAGS) if (state[k] !== DEFAULTS[k]) h.set(k, state[k] ? "1" : "0");
  h.set("speeds", state.speeds.join(":"));
  h.set("speed", String(state.speed));
  if (state.y_range) h.set("y", state.y_range.join(":"));
  for (const [k, v] of Object.entries(state.set)) h.set("set." + k, String(v));
  const notes = [];
  for (const [id, file] of Object.entries(uploads)) {
    if (!file) continue;
    if (file.packed.length <= LINK_LIMIT) {
      h.set(id, file.name);
      h.set(id + ".z", file.packed);
    } else {
      notes.push(`\`${file.name}\` is too large to keep in the link: a link to this view needs it uploaded again`);
    }
  }
  $("upload-note").textContent = notes.join("; ");
  history.replaceState(null, "", "#" + h.toString());
}

function request() {
  const upload = (f) => (f ? { name: f.name, text: f.text } : null);
  return {
    model: state.model, params: state.params, rider: state.rider || null, tyre: state.tyre || null,
    bicycle_file: upload(uploads.bicycle_file), rider_file: upload(uploads.rider_file),
    set: state.set, speeds: state.speeds, speed: state.speed, y_range: state.y_range, form: state.form,
    response: state.response, input: state.input || null, centres: state.centres, ellipses: state.ellipses,
    stable_band: state.stable_band, control_input: state.control_input, control_rule: state.control_rule,
  };
}

async function post(path, body) {
  return fetch(path, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
}

function clearErrors() {
  for (const e of document.querySelectorAll(".error")) e.textContent = "";
}

function showError(refusal) {
  const field = refusal.field || "other";
  const target = $("err-" + field) || $("err-other");
  target.textContent = refusal.error;
  const input = document.querySelector(`[data-name="${field.slice(4)}"]`);
  if (field.startsWith("set.") && input) input.title = refusal.error;
}

// The plots the view leaves out (`plot::DEFERRED`): asked for once the view is answered, drawn
// when they come.
const DEFERRED = ["hqm"];

// An SVG made fit to share the page with the others: its clip paths' ids its own (every chart
// calls its first `clip0`, and the page's first of them would clip all the others).
function embed(svg, kind) {
  return svg.replaceAll('id="clip', `id="${kind}-clip`).replaceAll("url(#clip", `url(#${kind}-clip`);
}

let pending = 0;
async function refresh() {
  const mine = ++pending;
  const started = performance.now();
  toHash();
  const asked = request();
  const response = await post("/api/view", asked);
  if (mine !== pending) return; // a newer edit is on its way
  clearErrors();
  const body = await response.json();
  if (!response.ok) { showError(body); return; }
  const answered = performance.now();
  // Asked for now, so the server makes them while the page draws the view (not before it).
  const deferred = DEFERRED.map((kind) => [kind, post(`/api/plot/${kind}.svg`, asked)]);
  last = body;
  draw(body);
  const ms = performance.now() - started;
  const made = Number((response.headers.get("server-timing") || "").split("dur=")[1]);
  const server = Number.isFinite(made) ? `the server's work ${made.toFixed(0)} ms of ` : "";
  const times = `${server}the answer's ${(answered - started).toFixed(0)} ms, drawing ${(ms - (answered - started)).toFixed(0)} ms`;
  $("status").textContent = `updated in ${ms.toFixed(0)} ms (${times})`;
  Object.assign($("status").dataset, { ms: String(ms), answered: String(answered - started), server: String(made) });
  for (const [kind, answer] of deferred) {
    const r = await answer;
    if (mine !== pending) return;
    $("figure-" + kind).hidden = !r.ok;
    $("plot-" + kind).innerHTML = r.ok ? embed(await r.text(), kind) : "";
  }
  const all = performance.now() - started;
  $("status").textContent = `updated in ${ms.toFixed(0)} ms (${times}; the metric against speed in ${all.toFixed(0)} ms)`;
  $("status").dataset.all = String(all);
}

function number(x) { return x === null || x === undefined ? "none" : String(x); }

// Six digits, the whole number on hover (downloads keep every digit).
function short(x) {
  return x === null || x === undefined ? "none" : `<span title="${x}">${Number(x).toPrecision(6)}</span>`;
}

function escape(text) {
  return String(text).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;").replace(/"/g, "&quot;");
}

function draw(v) {
  for (const figure of document.querySelectorAll("#plots figure")) {
    const kind = figure.id.slice("figure-".length);
    if (DEFERRED.includes(kind)) continue;
    figure.hidden = !(kind in v.plots);
    $("plot-" + kind).innerHTML = v.plots[kind] ? embed(v.plots[kind], kind) : "";
  }
  const c = v.critical, s = c.std || {};
  const row = (name) => `<tr><td>${name}</td><td id="critical-${name}">${number(c[name])}${s[name] ? " ± " + s[name].toPrecision(3) : ""}</td><td>m/s</td></tr>`;
  $("critical").innerHTML = `<table>${row("weave")}${row("capsize")}${row("bifurcation")}</table>`;
  $("warnings").textContent = v.warnings.join(" ");
  drawControl(v);
  const input = $("input");
  input.innerHTML = "";
  for (const name of v.inputs) option(input, name);
  input.value = state.input && v.inputs.includes(state.input) ? state.input : v.inputs[0] || "";
  drawParameters(v.parameters);
  const slider = $("speed");
  slider.min = String(state.speeds[0]); slider.max = String(state.speeds[1]);
  slider.value = String(state.speed); $("speed-value").textContent = String(state.speed);
}

// The speed under the pointer on the eigenvalue plot (its speed axis spans the sweep, its plot area
// is its clip path's rectangle), or null outside the plot area.
function speedAt(event) {
  const svg = $("plot-eig").querySelector("svg"), area = $("plot-eig").querySelector("clipPath rect");
  if (!svg || !area || !last) return null;
  const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(svg.getScreenCTM().inverse());
  const x0 = Number(area.getAttribute("x")), width = Number(area.getAttribute("width"));
  const f = (p.x - x0) / width;
  if (f < 0 || f > 1) return null;
  const speeds = last.speeds;
  return speeds[0] + f * (speeds[speeds.length - 1] - speeds[0]);
}

// The eigenvalues at the sweep's speed nearest `v`, one line.
function readout(v) {
  const speeds = last.speeds;
  let i = 0;
  for (let k = 1; k < speeds.length; k++) if (Math.abs(speeds[k] - v) < Math.abs(speeds[i] - v)) i = k;
  const parts = last.eigenvalues[i].map(([re, im], k) => {
    const z = im === 0 ? re.toPrecision(4) : `${re.toPrecision(4)} ${im < 0 ? "-" : "+"} ${Math.abs(im).toPrecision(4)}i`;
    return `${last.modes[k]} ${z}`;
  });
  return `at ${speeds[i].toPrecision(4)} m/s: ${parts.join(", ")} [1/s]`;
}

function drawControl(v) {
  const p = v.control;
  if (!p) { $("control").innerHTML = `<p id="control-failure">${escape(v.control_failure || "")}</p>`; return; }
  const rows = Object.entries(p.gains).map(([gain, value], k) => {
    const crossover = Object.values(p.crossovers)[k];
    return `<tr><td>${gain}</td><td>${short(value)}</td><td>${crossover === undefined ? "" : short(crossover)}</td></tr>`;
  });
  $("control").innerHTML = `<table><tr><th>gain</th><th>value</th><th>crossover rad/s</th></tr>${rows.join("")}</table>
    <p id="control-hqm">handling quality metric: peak ${short(p.hqm_peak)} at ${short(p.hqm_frequency)} rad/s</p>`;
}

// The parameters shown, as `group/name` (a table of the same ones is updated in place: rebuilding
// it costs as much as drawing all the plots).
let shownParameters = "";

function drawParameters(parameters) {
  const shown = parameters.map((p) => `${p.group}/${p.name}`).join("\n");
  if (shown === shownParameters) {
    for (const p of parameters) {
      const input = document.querySelector(`#parameters input[data-name="${CSS.escape(p.name)}"]`);
      const row = input.closest("tr");
      if (document.activeElement !== input) input.value = String(p.value);
      row.className = p.name in state.set ? "edited" : "";
      row.querySelector(".unit").textContent = p.unit + (p.std ? ` ± ${p.std.toPrecision(3)}` : "");
    }
    return;
  }
  shownParameters = shown;
  const groups = new Map();
  for (const p of parameters) {
    if (!groups.has(p.group)) groups.set(p.group, []);
    groups.get(p.group).push(p);
  }
  const html = [];
  for (const [group, list] of groups) {
    html.push(`<h3>${escape(group)}</h3><table>`);
    for (const p of list) {
      const edited = p.name in state.set ? " class=\"edited\"" : "";
      const std = p.std ? ` ± ${p.std.toPrecision(3)}` : "";
      const doc = escape(p.doc);
      html.push(`<tr${edited}><td title="${doc}">${escape(p.name)}</td><td><input data-name="${escape(p.name)}" value="${p.value}" title="${doc}"></td><td class="unit">${escape(p.unit)}${std}</td></tr>`);
    }
    html.push("</table>");
  }
  $("parameters").innerHTML = html.join("");
  for (const input of document.querySelectorAll("#parameters input")) {
    input.addEventListener("change", () => {
      const x = Number(input.value);
      if (input.value.trim() === "" || !Number.isFinite(x)) { $("err-other").textContent = `${input.dataset.name}: "${input.value}" is not a number`; return; }
      state.set[input.dataset.name] = x;
      refresh();
    });
  }
}

function save(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob); a.download = name;
  document.body.appendChild(a); a.click(); a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// A plot as SVG or PNG, or its numbers as CSV or JSON, as the server makes them.
async function download(kind, ext) {
  const response = await post(`/api/plot/${kind}.${ext}`, request());
  if (!response.ok) { showError(await response.json()); return; }
  save(await response.blob(), `${kind}.${ext}`);
}

function option(select, value, text) {
  const o = document.createElement("option"); o.value = value; o.textContent = text || value; select.appendChild(o);
}

async function start() {
  await fromHash();
  const catalogue = await (await fetch("/api/catalogue")).json();
  for (const m of catalogue.models) option($("model"), m.name, m.name);
  for (const s of catalogue.sets) option($("params"), s, `${s} (set)`);
  for (const b of catalogue.bicycles) option($("params"), b, `${b} (bicycle)`);
  for (const r of catalogue.riders) option($("rider"), r);
  for (const t of catalogue.tyres) option($("tyre"), t);
  const onTyres = new Set(catalogue.models.filter((m) => m.tyres).map((m) => m.name));
  const showTyre = () => { $("tyre_field").hidden = !onTyres.has(state.model); };
  showTyre();
  for (const k of ["model", "params", "rider", "tyre", "response", "control_input", "control_rule"]) $(k).value = state[k];
  for (const k of FLAGS) $(k).checked = state[k];
  [$("speed_from").value, $("speed_to").value, $("speed_count").value] = state.speeds.map(String);
  if (state.y_range) [$("y_min").value, $("y_max").value] = state.y_range.map(String);
  $("model").addEventListener("change", () => {
    state.model = $("model").value; state.set = {}; state.input = "";
    if (!onTyres.has(state.model)) { state.tyre = ""; $("tyre").value = ""; }
    showTyre(); refresh();
  });
  $("tyre").addEventListener("change", () => { state.tyre = $("tyre").value; state.set = {}; refresh(); });
  $("params").addEventListener("change", () => { state.params = $("params").value; uploads.bicycle_file = null; $("bicycle_file").value = ""; state.set = {}; refresh(); });
  $("rider").addEventListener("change", () => { state.rider = $("rider").value; uploads.rider_file = null; $("rider_file").value = ""; refresh(); });
  for (const id of ["response", "input", "control_input", "control_rule"]) {
    $(id).addEventListener("change", () => { state[id] = $(id).value; refresh(); });
  }
  for (const id of FLAGS) $(id).addEventListener("change", () => { state[id] = $(id).checked; refresh(); });
  for (const id of Object.keys(uploads)) {
    $(id).addEventListener("change", async () => {
      const file = $(id).files[0];
      if (file) {
        const text = await file.text();
        uploads[id] = { name: file.name, text, packed: await pack(text) };
      } else {
        uploads[id] = null;
      }
      state.set = {};
      refresh();
    });
  }
  for (const id of ["speed_from", "speed_to", "speed_count"]) {
    $(id).addEventListener("change", () => { state.speeds = [Number($("speed_from").value), Number($("speed_to").value), Number($("speed_count").value)]; refresh(); });
  }
  for (const id of ["y_min", "y_max"]) {
    $(id).addEventListener("change", () => {
      const a = $("y_min").value.trim(), b = $("y_max").value.trim();
      state.y_range = a && b ? [Number(a), Number(b)] : null; refresh();
    });
  }
  $("plot-eig").addEventListener("mousemove", (event) => {
    const v = speedAt(event);
    if (v !== null) $("eig-readout").textContent = readout(v);
  });
  $("plot-eig").addEventListener("click", (event) => {
    const v = speedAt(event);
    if (v === null) return;
    state.speed = Number(v.toFixed(2));
    refresh();
  });
  let timer = null;
  $("speed").addEventListener("input", () => {
    state.speed = Number($("speed").value); $("speed-value").textContent = String(state.speed);
    clearTimeout(timer); timer = setTimeout(refresh, 30);
  });
  $("reset").addEventListener("click", () => { state.set = {}; refresh(); });
  $("form").checked = state.form === "benchmark";
  $("form").addEventListener("change", () => { state.form = $("form").checked ? "benchmark" : "moore"; state.set = {}; refresh(); });
  for (const span of document.querySelectorAll("span.downloads[data-plot]")) {
    for (const ext of ["svg", "png", "csv", "json"]) {
      const b = document.createElement("button");
      b.dataset.plot = span.dataset.plot; b.dataset.ext = ext; b.textContent = ext.toUpperCase();
      span.appendChild(b);
    }
  }
  for (const b of document.querySelectorAll("button[data-plot]")) b.addEventListener("click", () => download(b.dataset.plot, b.dataset.ext));
  $("download-toml").addEventListener("click", async () => {
    const response = await post("/api/set.toml", request());
    if (!response.ok) { showError(await response.json()); return; }
    save(await response.blob(), "parameters.toml");
  });
  refresh();
}

start();
