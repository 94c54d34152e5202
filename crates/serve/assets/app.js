// The explorer's page: the state is the request the server reads (`view::Request`), kept in the
// URL's hash so a link reproduces a view (uploads are not: they stay in the page); every change
// asks the server for the whole view again and redraws it.
"use strict";

const $ = (id) => document.getElementById(id);
let state = {
  model: "whipple", params: "benchmark", rider: "", set: {},
  speeds: [0, 10, 201], speed: 5, y_range: null, form: "moore",
};
let uploads = { bicycle_file: null, rider_file: null };
let last = null;

function fromHash() {
  const h = new URLSearchParams(location.hash.slice(1));
  if (h.has("model")) state.model = h.get("model");
  if (h.has("params")) state.params = h.get("params");
  if (h.has("rider")) state.rider = h.get("rider");
  if (h.has("speeds")) state.speeds = h.get("speeds").split(":").map(Number);
  if (h.has("speed")) state.speed = Number(h.get("speed"));
  if (h.has("y")) state.y_range = h.get("y").split(":").map(Number);
  if (h.has("form")) state.form = h.get("form");
  state.set = {};
  for (const [k, v] of h.entries()) if (k.startsWith("set.")) state.set[k.slice(4)] = Number(v);
}

function toHash() {
  const h = new URLSearchParams();
  h.set("model", state.model);
  h.set("params", state.params);
  if (state.rider) h.set("rider", state.rider);
  h.set("speeds", state.speeds.join(":"));
  h.set("speed", String(state.speed));
  if (state.y_range) h.set("y", state.y_range.join(":"));
  if (state.form !== "moore") h.set("form", state.form);
  for (const [k, v] of Object.entries(state.set)) h.set("set." + k, String(v));
  history.replaceState(null, "", "#" + h.toString());
}

function request() {
  return {
    model: state.model, params: state.params, rider: state.rider || null,
    bicycle_file: uploads.bicycle_file, rider_file: uploads.rider_file,
    set: state.set, speeds: state.speeds, speed: state.speed, y_range: state.y_range, form: state.form,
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
  const target = $("err-" + field) || $("err-" + field.replace(/^set\..*/, "other")) || $("err-other");
  target.textContent = refusal.error;
  const input = document.querySelector(`[data-name="${field.slice(4)}"]`);
  if (field.startsWith("set.") && input) input.title = refusal.error;
}

let pending = 0;
async function refresh() {
  const mine = ++pending;
  const started = performance.now();
  toHash();
  const response = await post("/api/view", request());
  if (mine !== pending) return; // a newer edit is on its way
  clearErrors();
  const body = await response.json();
  if (!response.ok) { showError(body); return; }
  last = body;
  draw(body);
  $("status").textContent = `updated in ${(performance.now() - started).toFixed(0)} ms`;
  $("status").dataset.ms = String(performance.now() - started);
}

function number(x) { return x === null || x === undefined ? "none" : String(x); }

function draw(v) {
  for (const kind of ["eig", "locus", "modes", "response", "side"]) $("plot-" + kind).innerHTML = v.plots[kind];
  const c = v.critical, s = c.std || {};
  const row = (name) => `<tr><td>${name}</td><td id="critical-${name}">${number(c[name])}${s[name] ? " ± " + s[name].toPrecision(3) : ""}</td><td>m/s</td></tr>`;
  $("critical").innerHTML = `<table>${row("weave")}${row("capsize")}${row("bifurcation")}</table>`;
  $("warnings").textContent = v.warnings.join(" ");
  drawParameters(v.parameters);
  const slider = $("speed");
  slider.min = String(state.speeds[0]); slider.max = String(state.speeds[1]);
  slider.value = String(state.speed); $("speed-value").textContent = String(state.speed);
}

function drawParameters(parameters) {
  const groups = new Map();
  for (const p of parameters) {
    if (!groups.has(p.group)) groups.set(p.group, []);
    groups.get(p.group).push(p);
  }
  const html = [];
  for (const [group, list] of groups) {
    html.push(`<h3>${group}</h3><table>`);
    for (const p of list) {
      const edited = p.name in state.set ? " class=\"edited\"" : "";
      const std = p.std ? ` ± ${p.std.toPrecision(3)}` : "";
      html.push(`<tr${edited}><td title="${p.doc}">${p.name}</td><td><input data-name="${p.name}" value="${p.value}" title="${p.doc}"></td><td class="unit">${p.unit}${std}</td></tr>`);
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

function eigenvalueCsv(v) {
  const header = ["speed"];
  v.modes.forEach((m, k) => header.push(`re${k + 1} ${m}`, `im${k + 1} ${m}`));
  const lines = [header.join(",")];
  v.speeds.forEach((speed, i) => lines.push([speed, ...v.eigenvalues[i].flat()].join(",")));
  return lines.join("\n") + "\n";
}

async function downloadPlot(kind, ext) {
  const response = await post(`/api/plot/${kind}.${ext}`, request());
  if (!response.ok) { showError(await response.json()); return; }
  save(await response.blob(), `${kind}.${ext}`);
}

function option(select, value, text) {
  const o = document.createElement("option"); o.value = value; o.textContent = text || value; select.appendChild(o);
}

async function start() {
  fromHash();
  const catalogue = await (await fetch("/api/catalogue")).json();
  for (const m of catalogue.models) option($("model"), m.name, m.name);
  for (const s of catalogue.sets) option($("params"), s, `${s} (set)`);
  for (const b of catalogue.bicycles) option($("params"), b, `${b} (bicycle)`);
  for (const r of catalogue.riders) option($("rider"), r);
  $("model").value = state.model; $("params").value = state.params; $("rider").value = state.rider;
  [$("speed_from").value, $("speed_to").value, $("speed_count").value] = state.speeds.map(String);
  if (state.y_range) [$("y_min").value, $("y_max").value] = state.y_range.map(String);
  $("model").addEventListener("change", () => { state.model = $("model").value; state.set = {}; refresh(); });
  $("params").addEventListener("change", () => { state.params = $("params").value; uploads.bicycle_file = null; $("bicycle_file").value = ""; state.set = {}; refresh(); });
  $("rider").addEventListener("change", () => { state.rider = $("rider").value; uploads.rider_file = null; $("rider_file").value = ""; refresh(); });
  for (const id of ["bicycle_file", "rider_file"]) {
    $(id).addEventListener("change", async () => {
      const file = $(id).files[0];
      uploads[id] = file ? { name: file.name, text: await file.text() } : null;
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
  let timer = null;
  $("speed").addEventListener("input", () => {
    state.speed = Number($("speed").value); $("speed-value").textContent = String(state.speed);
    clearTimeout(timer); timer = setTimeout(refresh, 30);
  });
  $("reset").addEventListener("click", () => { state.set = {}; refresh(); });
  $("form").checked = state.form === "benchmark";
  $("form").addEventListener("change", () => { state.form = $("form").checked ? "benchmark" : "moore"; state.set = {}; refresh(); });
  for (const b of document.querySelectorAll("button[data-plot]")) b.addEventListener("click", () => downloadPlot(b.dataset.plot, b.dataset.ext));
  $("download-csv").addEventListener("click", () => last && save(new Blob([eigenvalueCsv(last)], { type: "text/csv" }), "eigenvalues.csv"));
  $("download-json").addEventListener("click", () => {
    if (!last) return;
    const { plots, ...data } = last;
    save(new Blob([JSON.stringify(data, null, 1)], { type: "application/json" }), "view.json");
  });
  $("download-toml").addEventListener("click", async () => {
    const response = await post("/api/set.toml", request());
    if (!response.ok) { showError(await response.json()); return; }
    save(await response.blob(), "parameters.toml");
  });
  refresh();
}

start();
