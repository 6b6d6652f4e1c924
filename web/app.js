// stablegrasp explorer: the page's controls, its URL and its figures. Every number and figure
// comes from the server's API (/api/...), which answers with the CLI's own reports and
// drawings; this script only asks, places and draws what it is given.
"use strict";

// The paper's design parameters (Table I), by their symbols as `--set` takes them, with the
// slider's range. The defaults come from the server (the design of /api/equilibria).
const PARAMS = [
  { sym: "L0", label: "L0", title: "half palm width", unit: "mm", min: 0, max: 100, step: 0.5 },
  { sym: "L1", label: "L1", title: "proximal phalanx length", unit: "mm", min: 20, max: 160, step: 0.5 },
  { sym: "L2", label: "L2", title: "distal phalanx length", unit: "mm", min: 20, max: 160, step: 0.5 },
  { sym: "r1", label: "r1", title: "proximal pulley radius", unit: "mm", min: 1, max: 40, step: 0.1 },
  { sym: "r2", label: "r2", title: "distal pulley radius", unit: "mm", min: 0.5, max: 20, step: 0.1 },
  { sym: "d", label: "d", title: "distal thickness offset", unit: "mm", min: 0, max: 30, step: 0.1 },
  { sym: "Rph", label: "Rph", title: "radius of the concave distal phalanx", unit: "mm", min: 30, max: 400, step: 1,
    special: { value: "inf", label: "straight" } },
  { sym: "theta2_ml", label: "θ2ML", title: "mechanical limit of the distal joint", unit: "rad", min: -0.5, max: 1.6, step: 0.005,
    special: { value: "none", label: "no limit" } },
  { sym: "K", label: "K", title: "torsion spring stiffness", unit: "N·mm/rad", min: 0, max: 300, step: 1 },
  { sym: "theta2_0", label: "θ20", title: "rest angle of the spring", unit: "rad", min: -1.5, max: 1.5, step: 0.01 },
  { sym: "Fa", label: "Fa", title: "cable tension", unit: "N", min: 0.5, max: 50, step: 0.1 },
  { sym: "Robj", label: "Robj", title: "object radius", unit: "mm", min: 5, max: 80, step: 0.5 },
];
const SYMBOLS = PARAMS.map((p) => p.sym);

// The design map's default axes: the paper's design space of Fig. 11 (Rph × θ2ML).
const MAP_DEFAULT = { x: "Rph:80:250:60", y: "theta2_ml:-0.2:1.4:60" };
const MAP_MAX_CELLS = 40000; // the server's cap (MAX_MAP_CELLS)
const DEBOUNCE_MS = 25;
const MAP_DEBOUNCE_MS = 150;

const state = {
  defaults: {}, // symbol -> text of the default value
  text: {}, // symbol -> text as typed (a number); the switches below override it
  special: {}, // symbol -> whether its switch (straight, no limit) is on
  equilibrium: null, // the equilibrium drawn (1 = lowest Y), null: the CLI's default
  equilibria: [],
  generation: 0,
  inputAt: null, // performance.now() of the change being answered
  mapKey: null, // the query of the map on screen
  mapAxes: null, // [{sym, from, to, n}, ...] of the map on screen
  svg: {}, // figure id -> the server's SVG text (for downloads)
  controllers: [],
};
window.explorerTimings = []; // one record per update: ms from the change to each redraw

const $ = (sel) => document.querySelector(sel);

// ---- controls ----------------------------------------------------------------------------

function buildControls() {
  const box = $("#params");
  for (const p of PARAMS) {
    const row = document.createElement("div");
    row.className = "param";
    row.title = p.title;
    row.innerHTML = `
      <label class="name" for="num-${p.sym}">${p.label} <span class="unit">[${p.unit}]</span></label>
      <input type="range" name="${p.sym}" id="range-${p.sym}" min="${p.min}" max="${p.max}" step="${p.step}" aria-label="${p.label} slider">
      <input type="text" inputmode="decimal" name="${p.sym}" id="num-${p.sym}" class="num" spellcheck="false">
      ${p.special ? `<label class="switch"><input type="checkbox" name="${p.sym}" value="${p.special.value}" id="special-${p.sym}"> ${p.special.label}</label>` : ""}`;
    box.appendChild(row);
    row.querySelector(`#range-${p.sym}`).addEventListener("input", (e) => {
      state.text[p.sym] = e.target.value;
      state.special[p.sym] = false;
      showParam(p.sym);
      changed();
    });
    row.querySelector(`#num-${p.sym}`).addEventListener("input", (e) => {
      state.text[p.sym] = e.target.value.trim();
      state.special[p.sym] = false;
      showParam(p.sym, true);
      changed();
    });
    if (p.special) {
      row.querySelector(`#special-${p.sym}`).addEventListener("change", (e) => {
        state.special[p.sym] = e.target.checked;
        showParam(p.sym);
        changed();
      });
    }
  }
  for (const axis of ["x", "y"]) {
    const select = $(`#map-${axis}`);
    for (const p of PARAMS) select.add(new Option(`${p.label} [${p.unit}]`, p.sym));
    for (const el of [select, $(`#map-${axis}-from`), $(`#map-${axis}-to`), $(`#map-${axis}-n`)]) {
      el.addEventListener(el.tagName === "SELECT" ? "change" : "input", (e) => {
        if (e.target === select) defaultAxisRange(axis);
        changed();
      });
    }
  }
  $("#equilibrium-select").addEventListener("change", (e) => {
    state.equilibrium = e.target.value ? Number(e.target.value) : null;
    markDrawn();
    changed(true);
  });
  $("#reset").addEventListener("click", () => {
    for (const s of SYMBOLS) setParam(s, state.defaults[s]);
    state.equilibrium = null;
    changed();
  });
  for (const b of document.querySelectorAll("button.download")) {
    b.addEventListener("click", () => downloadSvg(b.dataset.figure));
  }
}

// A new axis parameter: its slider's range, 40 points.
function defaultAxisRange(axis) {
  const p = PARAMS.find((q) => q.sym === $(`#map-${axis}`).value);
  $(`#map-${axis}-from`).value = String(p.min);
  $(`#map-${axis}-to`).value = String(p.max);
  $(`#map-${axis}-n`).value = "40";
}

// Set one parameter from a text: a number, or the switch's value (inf, none).
function setParam(sym, text) {
  const p = PARAMS.find((q) => q.sym === sym);
  const special = p.special && text.toLowerCase() === p.special.value;
  state.special[sym] = !!special;
  if (!special) state.text[sym] = text;
  showParam(sym);
}

// Show a parameter's value in its slider, number box and switch (`typing`: leave the number
// box as the user is typing it).
function showParam(sym, typing) {
  const p = PARAMS.find((q) => q.sym === sym);
  const range = $(`#range-${sym}`);
  const num = $(`#num-${sym}`);
  const on = !!state.special[sym];
  if (!typing) num.value = on ? p.special.value : state.text[sym];
  const x = Number(state.text[sym]);
  if (!on && state.text[sym] !== "" && Number.isFinite(x)) range.value = String(x);
  range.classList.toggle("off", on);
  if (p.special) $(`#special-${sym}`).checked = on;
}

// The text sent for a parameter: the switch's value or the number as typed.
function paramText(sym) {
  const p = PARAMS.find((q) => q.sym === sym);
  return state.special[sym] ? p.special.value : state.text[sym];
}

// The design as query parameters: the parameters that differ from the default (`omit`: the
// ones a map scans, which the design must leave free, as with `map --x/--y`).
function designQuery(omit = []) {
  const q = new URLSearchParams();
  for (const sym of SYMBOLS) {
    if (omit.includes(sym)) continue;
    const text = paramText(sym);
    if (text !== state.defaults[sym]) q.set(sym, text);
  }
  return q;
}

function axisText(axis) {
  return `${$(`#map-${axis}`).value}:${$(`#map-${axis}-from`).value}:${$(`#map-${axis}-to`).value}:${$(`#map-${axis}-n`).value}`;
}

function setAxis(axis, text) {
  const [sym, from, to, n] = text.split(":");
  if (!SYMBOLS.includes(sym) || n === undefined) return;
  $(`#map-${axis}`).value = sym;
  $(`#map-${axis}-from`).value = from;
  $(`#map-${axis}-to`).value = to;
  $(`#map-${axis}-n`).value = n;
}

// ---- the URL: the design, the map's axes and the drawn equilibrium -------------------------

function writeUrl() {
  const q = designQuery();
  for (const axis of ["x", "y"]) {
    const t = axisText(axis);
    if (t !== MAP_DEFAULT[axis]) q.set(axis, t);
  }
  if (state.equilibrium) q.set("equilibrium", String(state.equilibrium));
  const search = q.toString();
  history.replaceState(null, "", search ? `?${search}` : location.pathname);
}

function readUrl() {
  const q = new URLSearchParams(location.search);
  for (const sym of SYMBOLS) {
    if (q.has(sym)) setParam(sym, q.get(sym));
  }
  setAxis("x", q.get("x") || MAP_DEFAULT.x);
  setAxis("y", q.get("y") || MAP_DEFAULT.y);
  const n = Number(q.get("equilibrium"));
  state.equilibrium = Number.isInteger(n) && n >= 1 ? n : null;
}

// ---- requests and updates -----------------------------------------------------------------

let timer = null;
let mapTimer = null;

// Something changed (`drawingOnly`: only the drawn equilibrium). The first change after a
// quiet spell is answered at once (a click or an arrow key is one change); the changes that
// follow within DEBOUNCE_MS of each other (a drag) are coalesced into one update after the
// last of them, so a drag costs the server two updates, not one per pixel.
let pending = null; // null: nothing waits; else whether all that waits is drawing-only
function changed(drawingOnly) {
  state.inputAt = performance.now();
  const quiet = timer === null;
  clearTimeout(timer);
  if (quiet) update(drawingOnly);
  else pending = pending === null ? Boolean(drawingOnly) : pending && Boolean(drawingOnly);
  timer = setTimeout(() => {
    timer = null;
    if (pending !== null) {
      const only = pending;
      pending = null;
      update(only);
    }
  }, DEBOUNCE_MS);
}

// GET an API path; resolves to the body (text) or throws the server's message.
async function api(path, query, signal) {
  const res = await fetch(`/api/${path}?${query}`, { signal });
  const text = await res.text();
  if (!res.ok) {
    let message = text;
    try {
      message = JSON.parse(text).error;
    } catch (_) {
      /* not JSON: the text itself */
    }
    throw new ApiError(message);
  }
  return text;
}

class ApiError extends Error {}

async function update(drawingOnly) {
  const gen = ++state.generation;
  for (const c of state.controllers) c.abort();
  const controller = new AbortController();
  state.controllers = [controller];
  const signal = controller.signal;
  const t0 = state.inputAt ?? performance.now();
  const timing = { generation: gen };
  const stamp = (what) => {
    timing[what] = performance.now() - t0;
  };
  const current = () => gen === state.generation;
  writeUrl();
  const q = designQuery();
  $("#download-toml").href = `/api/design.toml?${q}`;
  $("#download-csv").href = `/api/pullout?${withParam(q, "format", "csv")}`;
  const errors = [];
  const guard = (p) =>
    p.catch((e) => {
      if (e instanceof ApiError && current()) errors.push(e.message);
      else if (e.name !== "AbortError") errors.push(String(e));
    });
  const tasks = [];
  if (!drawingOnly) {
    tasks.push(
      guard(
        api("equilibria", q, signal).then((text) => {
          if (!current()) return;
          showEquilibria(JSON.parse(text));
          stamp("equilibria");
        }),
      ),
    );
  }
  tasks.push(guard(drawDrawing(q, signal, current).then(() => stamp("drawing"))));
  if (!drawingOnly) {
    tasks.push(
      guard(
        api("figure/pullout", q, signal).then((svg) => {
          if (!current()) return;
          inlineSvg("pullout", svg);
          stamp("pullout");
        }),
      ),
    );
  }
  await Promise.all(tasks);
  if (!current()) return;
  // The landscape (a grid of 201 × 201 energies) after the three that must be quick, so that
  // it does not take the server's cores from them.
  if (!drawingOnly && !errors.length) {
    await guard(
      api("figure/landscape", q, signal).then((svg) => {
        if (!current()) return;
        inlineSvg("landscape", svg);
        stamp("landscape");
      }),
    );
    if (!current()) return;
  }
  showError(errors[0]);
  if (!drawingOnly) scheduleMap(errors.length > 0);
  window.explorerTimings.push(timing);
  document.body.dataset.generation = String(gen);
}

function withParam(q, key, value) {
  const r = new URLSearchParams(q);
  r.set(key, value);
  return r;
}

// The drawing at the selected equilibrium; a selection the new design does not have falls
// back to the default.
async function drawDrawing(q, signal, current) {
  const query = state.equilibrium ? withParam(q, "equilibrium", String(state.equilibrium)) : q;
  try {
    const svg = await api("figure/drawing", query, signal);
    if (current()) inlineSvg("drawing", svg);
  } catch (e) {
    if (state.equilibrium && e instanceof ApiError && /--equilibrium/.test(e.message) && current()) {
      state.equilibrium = null;
      writeUrl();
      return drawDrawing(q, signal, current);
    }
    if (e instanceof ApiError && /has no equilibrium/.test(e.message)) {
      $("#drawing").replaceChildren();
      return;
    }
    throw e;
  }
}

function showError(message) {
  const box = $("#error");
  box.hidden = !message;
  box.textContent = message || "";
  document.body.classList.toggle("has-error", !!message);
}

// ---- the equilibria table -----------------------------------------------------------------

function fmt(x, digits) {
  return x === null || x === undefined ? "–" : Number(x).toFixed(digits);
}

// The row of the equilibrium drawn: the selected one, else what `draw` draws by default (the
// first stable precision grasp, stable and valid, else the first equilibrium).
// `draw` numbers the closed form's equilibria (state free or limit) only; the general model's
// others (corner, power) are listed but not drawn.
function closedForm() {
  return state.equilibria.filter((e) => e.state === "free" || e.state === "limit");
}

function drawnIndex() {
  const eqs = closedForm();
  if (state.equilibrium) return state.equilibrium;
  const first = eqs.findIndex((e) => e.stable && e.valid);
  return eqs.length ? (first >= 0 ? first : 0) + 1 : null;
}

// The `draw` number of each row of the table (null for rows `draw` does not number).
function drawNumbers() {
  let k = 0;
  return state.equilibria.map((e) => (e.state === "free" || e.state === "limit" ? ++k : null));
}

function markDrawn() {
  const drawn = drawnIndex();
  const numbers = drawNumbers();
  $("#equilibria tbody").querySelectorAll("tr[data-y]").forEach((tr, i) => tr.classList.toggle("drawn", numbers[i] !== null && drawn === numbers[i]));
}

function showEquilibria(report) {
  const eqs = report.equilibria;
  state.equilibria = eqs;
  if (state.equilibrium && state.equilibrium > closedForm().length) state.equilibrium = null;
  const drawn = drawnIndex();
  const numbers = drawNumbers();
  const body = $("#equilibria tbody");
  body.replaceChildren();
  eqs.forEach((e, i) => {
    const tr = document.createElement("tr");
    tr.dataset.y = String(e.y);
    tr.dataset.stable = String(e.stable);
    tr.dataset.valid = String(e.valid);
    tr.dataset.state = e.state;
    tr.classList.toggle("drawn", numbers[i] !== null && drawn === numbers[i]);
    tr.classList.add(e.stable && e.valid ? "grasp" : e.stable ? "stable" : "unstable");
    tr.innerHTML = `<td>${i + 1}</td><td>${fmt(e.y, 2)}</td><td>${fmt(e.theta1, 4)}</td><td>${fmt(e.theta2, 4)}</td><td>${e.state}</td><td>${e.stable ? "yes" : "no"}</td><td>${e.valid ? "yes" : "no"}</td><td>${e.violations.join(", ") || "–"}</td>`;
    if (numbers[i] !== null) {
      tr.addEventListener("click", () => {
        state.equilibrium = numbers[i];
        $("#equilibrium-select").value = String(numbers[i]);
        markDrawn();
        changed(true);
      });
    } else {
      tr.classList.add("other");
      tr.title = "another contact (end corner, proximal phalanx, palm): listed, not drawn";
    }
    body.appendChild(tr);
  });
  if (!eqs.length) {
    const tr = document.createElement("tr");
    tr.className = "empty";
    tr.innerHTML = `<td colspan="8">no equilibrium</td>`;
    body.appendChild(tr);
  }
  const select = $("#equilibrium-select");
  select.replaceChildren(new Option("default (first stable grasp)", ""));
  closedForm().forEach((e, i) => select.add(new Option(`${i + 1}: Y = ${fmt(e.y, 1)} mm, ${e.state}, ${e.stable ? "stable" : "unstable"}`, String(i + 1))));
  select.value = state.equilibrium ? String(state.equilibrium) : "";
  const v = report.verdict;
  const verdict = $("#verdict");
  verdict.className = v.stable_grasp ? "ok" : "bad";
  verdict.textContent = v.stable_grasp
    ? `stable precision grasp at Y = ${fmt(v.y, 1)} mm`
    : `no stable precision grasp (${String(v.reason).replaceAll("_", " ")})`;
}

// ---- figures ------------------------------------------------------------------------------

// Put the server's SVG document into the page's <svg id=...>: its content, its view box, and
// its ids made unique to the figure (each figure clips to its own plotting area).
function inlineSvg(id, text) {
  state.svg[id] = text;
  const unique = text.replaceAll("plot-area", `plot-area-${id}`);
  const doc = new DOMParser().parseFromString(unique, "image/svg+xml");
  const root = doc.documentElement;
  const target = document.getElementById(id);
  const w = root.getAttribute("width");
  const h = root.getAttribute("height");
  target.setAttribute("viewBox", root.getAttribute("viewBox") || `0 0 ${w} ${h}`);
  target.replaceChildren(...Array.from(root.childNodes, (n) => document.importNode(n, true)));
}

function downloadSvg(id) {
  const text = state.svg[id];
  if (!text) return;
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type: "image/svg+xml" }));
  a.download = `${id}.svg`;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// ---- the design map -----------------------------------------------------------------------

function readAxes() {
  return ["x", "y"].map((axis) => ({
    sym: $(`#map-${axis}`).value,
    from: Number($(`#map-${axis}-from`).value),
    to: Number($(`#map-${axis}-to`).value),
    n: Number($(`#map-${axis}-n`).value),
  }));
}

// The map follows the other figures; it is computed again only when the design changes in
// something other than its two axes (moving along them only moves the marker).
function scheduleMap(designError) {
  clearTimeout(mapTimer);
  const axes = readAxes();
  const q = designQuery(axes.map((a) => a.sym));
  q.set("x", axisText("x"));
  q.set("y", axisText("y"));
  const key = q.toString();
  const status = $("#map-status");
  if (key === state.mapKey || designError) {
    status.classList.remove("busy");
    if (designError) status.textContent = "";
    placeMarker();
    return;
  }
  const cells = axes[0].n * axes[1].n;
  status.textContent = cells > MAP_MAX_CELLS ? "" : "computing…";
  status.classList.add("busy");
  mapTimer = setTimeout(async () => {
    const t0 = performance.now();
    try {
      const svg = await api("figure/map", q);
      if (readAxesKey() !== key) return; // superseded
      inlineSvg("map", svg);
      state.mapKey = key;
      state.mapAxes = axes;
      placeMarker();
      status.textContent = `${axes[0].n} × ${axes[1].n} designs, ${Math.round(performance.now() - t0)} ms`;
      showError(undefined);
    } catch (e) {
      if (readAxesKey() !== key) return;
      status.textContent = "";
      showError(e.message);
    } finally {
      status.classList.remove("busy");
    }
  }, MAP_DEBOUNCE_MS);
}

function readAxesKey() {
  const q = designQuery(readAxes().map((a) => a.sym));
  q.set("x", axisText("x"));
  q.set("y", axisText("y"));
  return q.toString();
}

// The plotting area of the map in SVG units and the data range it spans (cells are centred on
// the grid values, so the frame reaches half a cell beyond the first and last).
function mapFrame() {
  const rect = document.querySelector("#map #plot-area-map rect");
  if (!rect || !state.mapAxes) return null;
  const [ax, ay] = state.mapAxes;
  const half = (a) => (a.n > 1 ? (0.5 * (a.to - a.from)) / (a.n - 1) : 0.5);
  const x = Number(rect.getAttribute("x"));
  const y = Number(rect.getAttribute("y"));
  return {
    left: x,
    right: x + Number(rect.getAttribute("width")),
    top: y,
    bottom: y + Number(rect.getAttribute("height")),
    x: [ax.from - half(ax), ax.to + half(ax)],
    y: [ay.from - half(ay), ay.to + half(ay)],
    axes: [ax, ay],
  };
}

function placeMarker() {
  const svg = $("#map");
  svg.querySelector("#map-marker")?.remove();
  const f = mapFrame();
  if (!f) return;
  const vx = Number(paramText(f.axes[0].sym));
  const vy = Number(paramText(f.axes[1].sym));
  if (!Number.isFinite(vx) || !Number.isFinite(vy)) return;
  const px = f.left + ((vx - f.x[0]) / (f.x[1] - f.x[0])) * (f.right - f.left);
  const py = f.bottom - ((vy - f.y[0]) / (f.y[1] - f.y[0])) * (f.bottom - f.top);
  if (px < f.left || px > f.right || py < f.top || py > f.bottom) return;
  const ns = "http://www.w3.org/2000/svg";
  const g = document.createElementNS(ns, "g");
  g.id = "map-marker";
  g.innerHTML = `<circle cx="${px}" cy="${py}" r="9" fill="none" stroke="#fff" stroke-width="5"/>
    <circle cx="${px}" cy="${py}" r="9" fill="none" stroke="#d00" stroke-width="2.5"/>
    <line x1="${px - 15}" y1="${py}" x2="${px + 15}" y2="${py}" stroke="#d00" stroke-width="1.5"/>
    <line x1="${px}" y1="${py - 15}" x2="${px}" y2="${py + 15}" stroke="#d00" stroke-width="1.5"/>`;
  svg.appendChild(g);
}

// A click on the map moves the design to the clicked cell's values (rounded to a thousandth
// of the axis' span).
function mapClick(event) {
  const f = mapFrame();
  if (!f) return;
  const svg = $("#map");
  const pt = new DOMPoint(event.clientX, event.clientY).matrixTransform(svg.getScreenCTM().inverse());
  if (pt.x < f.left || pt.x > f.right || pt.y < f.top || pt.y > f.bottom) return;
  const vx = f.x[0] + ((pt.x - f.left) / (f.right - f.left)) * (f.x[1] - f.x[0]);
  const vy = f.y[0] + ((f.bottom - pt.y) / (f.bottom - f.top)) * (f.y[1] - f.y[0]);
  setParam(f.axes[0].sym, round(vx, f.x[1] - f.x[0]));
  setParam(f.axes[1].sym, round(vy, f.y[1] - f.y[0]));
  changed();
}

function round(v, span) {
  const decimals = Math.max(0, Math.ceil(-Math.log10(span / 1000)));
  return String(Number(v.toFixed(decimals)));
}

// ---- start --------------------------------------------------------------------------------

async function start() {
  buildControls();
  $("#map").addEventListener("click", mapClick);
  try {
    const report = JSON.parse(await api("equilibria", new URLSearchParams()));
    for (const sym of SYMBOLS) {
      const v = report.design[sym];
      state.defaults[sym] = v === null ? "none" : String(v);
    }
  } catch (e) {
    showError(`cannot reach the server: ${e.message}`);
    return;
  }
  for (const sym of SYMBOLS) setParam(sym, state.defaults[sym]);
  readUrl();
  await update();
}

start();
