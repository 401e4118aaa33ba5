// The live preview's page logic: sends the source and the controls' values to /api/render, shows
// the image, builds a control per parameter and marks the diagnostics at their lines.
"use strict";

const $ = (id) => document.getElementById(id);

// The server answers only requests that carry the token it printed in this page's address.
const token = new URLSearchParams(location.search).get("token") || "";
function api(path, options = {}) {
  const headers = Object.assign({}, options.headers, { "X-Mortar-Token": token });
  return fetch(path, Object.assign({}, options, { headers })).then((r) => {
    if (r.status === 403) return r.json().then((e) => { throw new Error(e.error || "refused (403)"); });
    return r.json();
  });
}
const source = $("source"), gutter = $("gutter"), costs = $("costs"), marksInner = $("marks-inner");

const state = {
  file: "shader.sl",
  compiledAs: "",      // the file name the server compiles the editor's text as (its diagnostics')
  params: [],          // the last good compile's parameters
  paramsKey: "",       // their description as text, to rebuild the controls only when it changes
  touched: {},         // NAME -> value the user set (the others keep the shader's default)
  asSlider: {},        // 0/1 floats the user switched from a checkbox to a slider
  diagnostics: [],
  profile: null,       // the last render's per-line profile (its lines of the editor's file)
  seq: 0,              // requests sent
  shown: 0,            // the newest request whose answer is on screen
  inflight: 0, inflightStart: 0, pending: false,
  renders: 0,          // answers applied (the browser test waits on it)
  limits: { max_side: 1024, max_spp: 64 },
};

// --- colour: the picker shows what the image shows (sRGB); the shader gets linear values ---
const toSrgb = (x) => { x = Math.min(1, Math.max(0, x)); return x <= 0.0031308 ? 12.92 * x : 1.055 * Math.pow(x, 1 / 2.4) - 0.055; };
const toLinear = (x) => (x <= 0.04045 ? x / 12.92 : Math.pow((x + 0.055) / 1.055, 2.4));
const hexOf = (rgb) => "#" + rgb.map((c) => Math.round(toSrgb(c) * 255).toString(16).padStart(2, "0")).join("");
const rgbOf = (hex) => [1, 3, 5].map((i) => toLinear(parseInt(hex.slice(i, i + 2), 16) / 255));
const fmt = (x) => (Math.abs(x) >= 100 ? x.toFixed(1) : Math.abs(x) >= 1 ? x.toFixed(3) : x.toPrecision(3)).replace(/\.?0+$/, "") || "0";

// --- the editor ---------------------------------------------------------------------------------
function lineHeight() { return parseFloat(getComputedStyle(source).lineHeight) || 19; }
function padTop() { return parseFloat(getComputedStyle(source).paddingTop) || 8; }

function renderGutter() {
  const lines = source.value.split("\n").length;
  const worst = {};
  for (const d of state.diagnostics) {
    if (d.file !== state.compiledAs || !d.line) continue;
    if (d.severity === "error" || !worst[d.line]) worst[d.line] = d;
  }
  const frag = document.createDocumentFragment();
  for (let i = 1; i <= lines + 1; i++) {
    const div = document.createElement("div");
    div.textContent = i <= lines ? String(i) : "";
    if (worst[i]) { div.className = worst[i].severity; div.title = worst[i].message; }
    frag.appendChild(div);
  }
  gutter.replaceChildren(frag);
  syncScroll();
}

// The cost gutter: each line's share of the VM's time, as text and as a bar, from the last render
// that profiled; the tooltip has the line's time, counts and builtins. Included files' lines are
// summed in the timing line under the image.
function renderCosts() {
  const lines = source.value.split("\n").length;
  const byLine = {};
  const p = state.profile;
  // Shares of the time spent in lines: the VM's entry and exit (mostly the profile's own clock
  // reads, a large part for a cheap shader) is left to the timing line.
  let inLines = 1;
  if (p) for (const l of p.lines) if (!l.file) inLines -= l.share;
  if (p) for (const l of p.lines) if (l.file === state.compiledAs && l.line) byLine[l.line] = l;
  const frag = document.createDocumentFragment();
  for (let i = 1; i <= lines + 1; i++) {
    const div = document.createElement("div");
    const l = byLine[i];
    if (l) {
      const pct = inLines > 0 ? 100 * l.share / inLines : 0;
      div.textContent = pct >= 9.95 ? pct.toFixed(0) + "%" : pct >= 0.05 ? pct.toFixed(1) + "%" : "·";
      div.style.setProperty("--share", Math.min(1, l.share * 2).toFixed(3));
      div.className = "cost";
      const builtins = l.builtins.slice(0, 3).map((b) => `${b.name} ${Math.round(100 * b.share)}%`).join(", ");
      div.title = `line ${i}: ${l.ms.toFixed(3)} ms, ${pct.toFixed(1)}% of the shader's lines (${(100 * l.share).toFixed(1)}% of ` +
        `${p.ms.toFixed(1)} ms in the VM); ` +
        `${l.instructions} instructions, ${l.lanes} instructions × lanes` + (builtins ? `; ${builtins}` : "");
    }
    frag.appendChild(div);
  }
  costs.replaceChildren(frag);
  costs.hidden = !$("profile").checked;
  syncScroll();
}

// The visual column of a 1-based byte column, with tabs at every 4 columns.
function visualColumn(text, column) {
  let v = 0;
  for (let i = 0; i < Math.min(text.length, column - 1); i++) v = text[i] === "\t" ? (Math.floor(v / 4) + 1) * 4 : v + 1;
  return v;
}

function renderMarks() {
  const lines = source.value.split("\n");
  const lh = lineHeight(), top = padTop();
  const frag = document.createDocumentFragment();
  const seen = new Set();
  for (const d of state.diagnostics) {
    if (d.file !== state.compiledAs || !d.line || d.severity === "note" || seen.has(d.line)) continue;
    seen.add(d.line);
    const band = document.createElement("div");
    band.className = "band " + d.severity;
    band.dataset.line = d.line;
    band.style.top = top + (d.line - 1) * lh + "px";
    const text = lines[d.line - 1] || "";
    if (d.column > 0) {
      const word = /^[A-Za-z_0-9.]+/.exec(text.slice(d.column - 1));
      const sq = document.createElement("div");
      sq.className = "squiggle";
      sq.style.left = `calc(var(--pad) + ${visualColumn(text, d.column)}ch)`;
      sq.style.width = `${Math.max(1, word ? word[0].length : 1)}ch`;
      band.appendChild(sq);
    }
    const msg = document.createElement("div");
    msg.className = "msg";
    msg.textContent = d.message;
    band.appendChild(msg);
    frag.appendChild(band);
  }
  marksInner.replaceChildren(frag);
  syncScroll();
}

function syncScroll() {
  gutter.scrollTop = source.scrollTop;
  costs.scrollTop = source.scrollTop;
  marksInner.style.transform = `translateY(${-source.scrollTop}px)`;
  for (const sq of marksInner.querySelectorAll(".squiggle")) sq.style.marginLeft = -source.scrollLeft + "px";
}

function goToLine(line, column) {
  const lines = source.value.split("\n");
  let at = 0;
  for (let i = 0; i < line - 1 && i < lines.length; i++) at += lines[i].length + 1;
  at += Math.max(0, (column || 1) - 1);
  source.focus();
  source.setSelectionRange(at, at);
  const lh = lineHeight();
  if ((line - 1) * lh < source.scrollTop || line * lh > source.scrollTop + source.clientHeight)
    source.scrollTop = Math.max(0, (line - 4) * lh);
}

function renderDiagnostics() {
  const list = $("diagnostics");
  const frag = document.createDocumentFragment();
  const add = (d, cls) => {
    const li = document.createElement("li");
    li.className = cls;
    const where = d.line ? `${d.file}:${d.line}:${d.column}: ` : "";
    const sev = document.createElement("span");
    sev.className = "sev";
    sev.textContent = d.severity;
    li.append(where, sev, ": " + d.message);
    if (d.line && d.file === state.compiledAs) li.addEventListener("click", () => goToLine(d.line, d.column));
    frag.appendChild(li);
  };
  for (const d of state.diagnostics) {
    add(d, d.severity);
    for (const n of d.notes || []) add(n, "note");
  }
  list.replaceChildren(frag);
  const errors = state.diagnostics.filter((d) => d.severity === "error").length;
  const warnings = state.diagnostics.filter((d) => d.severity === "warning").length;
  const summary = $("summary");
  summary.textContent = errors ? `${errors} error${errors > 1 ? "s" : ""}` + (warnings ? `, ${warnings} warning${warnings > 1 ? "s" : ""}` : "")
                      : warnings ? `${warnings} warning${warnings > 1 ? "s" : ""}` : "compiles";
  summary.className = "summary " + (errors ? "bad" : "good");
}

// --- parameter controls -------------------------------------------------------------------------
function setValue(name, value) {
  state.touched[name] = value;
  const row = document.querySelectorAll(`[data-param="${CSS.escape(name)}"]`);
  row.forEach((el) => el.classList.add("touched"));
  schedule(0);
}

function resetValue(name) {
  delete state.touched[name];
  state.paramsKey = "";  // rebuild, so the control shows the default again
  buildControls(state.params);
  schedule(0);
}

function slider(p, value, lo, hi, step) {
  const wrap = document.createElement("div");
  wrap.className = "control";
  const range = document.createElement("input");
  range.type = "range";
  const num = document.createElement("input");
  num.type = "number";
  lo = Math.min(lo, value); hi = Math.max(hi, value);
  Object.assign(range, { min: lo, max: hi, step: step, value: value });
  Object.assign(num, { step: step, value: fmt(value) });
  range.addEventListener("input", () => { num.value = fmt(+range.value); setValue(p.name, +range.value); });
  num.addEventListener("input", () => {
    const v = parseFloat(num.value);
    if (!Number.isFinite(v)) return;
    if (v < +range.min) range.min = v;
    if (v > +range.max) range.max = v;
    range.value = v;
    setValue(p.name, v);
  });
  wrap.append(range, num);
  return wrap;
}

function controlFor(p) {
  const value = p.name in state.touched ? state.touched[p.name] : p.default;
  const wrap = document.createElement("div");
  wrap.className = "control";
  if (p.output) {
    wrap.innerHTML = `<span class="fixed"></span>`;
    wrap.firstChild.textContent = "output";
    return wrap;
  }
  switch (p.control) {
  case "slider":
    return slider(p, value, p.min, p.max, p.step);
  case "checkbox": {
    if (state.asSlider[p.name]) return slider(p, value, p.min, Math.max(p.max, 2 * p.default, 1), p.step);
    const box = document.createElement("input");
    box.type = "checkbox";
    box.checked = value !== 0 && value !== false;
    box.addEventListener("change", () => setValue(p.name, box.checked ? 1 : 0));
    const label = document.createElement("span");
    label.className = "value";
    label.textContent = box.checked ? "1" : "0";
    box.addEventListener("change", () => (label.textContent = box.checked ? "1" : "0"));
    const more = document.createElement("button");
    more.className = "small";
    more.textContent = "slider";
    more.title = "Use a slider for this parameter";
    more.addEventListener("click", () => { state.asSlider[p.name] = true; state.paramsKey = ""; buildControls(state.params); });
    wrap.append(box, label, more);
    return wrap;
  }
  case "color": {
    const pick = document.createElement("input");
    pick.type = "color";
    pick.value = hexOf(value);
    const label = document.createElement("span");
    label.className = "value";
    const show = (rgb) => (label.textContent = rgb.map(fmt).join(", "));
    show(value);
    pick.addEventListener("input", () => { const rgb = rgbOf(pick.value); show(rgb); setValue(p.name, rgb); });
    wrap.append(pick, label);
    return wrap;
  }
  case "triple": {
    const inputs = [0, 1, 2].map((k) => {
      const n = document.createElement("input");
      n.type = "number";
      n.step = 0.1;
      n.className = "triple";
      n.value = fmt(value[k]);
      n.title = "xyz"[k];
      return n;
    });
    for (const n of inputs)
      n.addEventListener("input", () => {
        const v = inputs.map((i) => parseFloat(i.value));
        if (v.every(Number.isFinite)) setValue(p.name, v);
      });
    wrap.append(...inputs);
    return wrap;
  }
  case "text": {
    const t = document.createElement("input");
    t.type = "text";
    t.value = value;
    t.addEventListener("input", () => setValue(p.name, t.value));
    wrap.append(t);
    return wrap;
  }
  default: {
    const s = document.createElement("span");
    s.className = "fixed";
    s.textContent = JSON.stringify(p.default);
    wrap.append(s);
    return wrap;
  }
  }
}

function buildControls(params) {
  const key = JSON.stringify(params);
  if (key === state.paramsKey) return;
  state.paramsKey = key;
  state.params = params;
  // A value set for a parameter that changed type no longer fits: drop it.
  for (const name of Object.keys(state.touched)) {
    const p = params.find((q) => q.name === name);
    const v = state.touched[name];
    const fits = p && (p.control === "color" || p.control === "triple" ? Array.isArray(v) && v.length === 3
                     : p.control === "text" ? typeof v === "string" : typeof v === "number");
    if (!fits) delete state.touched[name];
  }
  const box = $("params");
  const frag = document.createDocumentFragment();
  for (const p of params) {
    const touched = p.name in state.touched ? " touched" : "";
    const name = document.createElement("div");
    name.className = "name" + touched;
    name.dataset.param = p.name;
    name.innerHTML = `<span class="type"></span>`;
    name.firstChild.textContent = (p.varying ? "varying " : "") + p.type + (p.length > 1 ? `[${p.length}]` : "");
    name.append(p.name);
    const control = controlFor(p);
    control.dataset.param = p.name;
    control.dataset.control = p.control;
    if (touched) control.classList.add("touched");
    const reset = document.createElement("div");
    reset.dataset.param = p.name;
    reset.className = touched.trim();
    const b = document.createElement("button");
    b.className = "small reset";
    b.textContent = "↺";
    b.title = "Back to the default";
    b.addEventListener("click", () => resetValue(p.name));
    reset.append(b);
    frag.append(name, control, reset);
  }
  if (!params.length) {
    const e = document.createElement("div");
    e.className = "empty";
    e.textContent = "this shader has no parameters";
    frag.append(e);
  }
  box.replaceChildren(frag);
}

// --- talking to the server ----------------------------------------------------------------------
let timer = 0;
function schedule(delay) {
  clearTimeout(timer);
  timer = setTimeout(send, delay);
}

// At most one request in flight, the latest change waiting behind it; one that takes long is
// overtaken (the server then cancels it).
function send() {
  const now = performance.now();
  if (state.inflight && now - state.inflightStart < 400) {
    state.pending = true;
    clearTimeout(timer);
    timer = setTimeout(send, 400 - (now - state.inflightStart));
    return;
  }
  state.pending = false;
  const seq = ++state.seq;
  state.inflight = seq;
  state.inflightStart = now;
  $("status").classList.add("busy");
  const res = +$("resolution").value;
  const body = {
    source: source.value, params: state.touched, object: $("object").value,
    width: res, height: res, spp: +$("spp").value, profile: $("profile").checked,
  };
  api("api/render", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) })
    .then((answer) => {
      if (answer.cancelled || seq < state.shown) return;
      state.shown = seq;
      apply(answer, performance.now() - now);
    })
    .catch((e) => { $("status").textContent = "no answer from slrender: " + e.message; })
    .finally(() => {
      if (state.inflight !== seq) return;
      state.inflight = 0;
      $("status").classList.remove("busy");
      if (state.pending) send();
    });
}

function apply(a, roundTrip) {
  // The server compiles every text under the starting file's name, also after an example loads.
  state.compiledAs = a.file || state.file;
  state.diagnostics = a.diagnostics || [];
  renderDiagnostics();
  renderGutter();
  renderMarks();
  if (a.ok || !a.compiled) state.profile = a.ok ? a.profile || null : state.profile;
  renderCosts();
  const viewer = document.querySelector(".viewer");
  if (a.compiled) buildControls(a.params);
  if (a.ok) {
    const img = $("image");
    img.src = "data:image/png;base64," + a.image;
    img.classList.toggle("upscaled", a.width < 512);
    viewer.classList.remove("stale");
    $("stale").hidden = true;
    const t = (x) => (x === undefined ? "–" : x < 10 ? x.toFixed(1) : Math.round(x));
    const compile = a.compile_cached ? "compile cached" : `compile ${t(a.compile_ms)}`;
    $("timing").textContent = `${a.width}×${a.height}, ${a.spp} spp: ${compile} · ` +
      `render ${t(a.render_ms)} · png ${t(a.encode_ms)} · round trip ${t(roundTrip)} ms`;
    if (a.profile) {
      // What the gutter cannot show: included files' lines, and the VM's entry and exit (no line).
      const sum = (keep) => a.profile.lines.filter(keep).reduce((s, l) => s + l.share, 0);
      const inc = sum((l) => l.file && l.file !== state.compiledAs), outside = sum((l) => !l.file);
      $("timing").textContent += ` · VM ${t(a.profile.ms)} ms, ${(100 * outside).toFixed(1)}% of it entering and leaving` +
        (inc > 0 ? `; included files ${(100 * inc / (1 - outside)).toFixed(1)}% of the lines` : "");
    }
    $("status").textContent = "rendered";
  } else {
    viewer.classList.toggle("stale", !!$("image").getAttribute("src"));
    $("stale").hidden = !$("image").getAttribute("src");
    $("stale").textContent = (a.error || "the render failed") + ": showing the last image that rendered";
    $("status").textContent = a.error || "failed";
  }
  const messages = $("messages");
  const frag = document.createDocumentFragment();
  const line = (cls, text) => { const d = document.createElement("div"); d.className = cls; d.textContent = text; frag.append(d); };
  if (!a.ok && a.error && a.error !== "the shader does not compile") line("error", "error: " + a.error);
  for (const w of a.warnings || []) line("warning", "warning: " + w);
  if (a.output) line("output", a.output);
  messages.replaceChildren(frag);
  state.renders++;
  document.body.dataset.renders = String(state.renders);
  document.body.dataset.ok = a.ok ? "1" : "0";
}

// --- start --------------------------------------------------------------------------------------
function loadSource(name, text) {
  source.value = text;
  state.file = name;
  $("filename").textContent = name;
  source.scrollTop = 0;
  state.diagnostics = [];
  state.profile = null;
  renderGutter();
  renderCosts();
  renderMarks();
  schedule(0);
}

source.addEventListener("input", () => { renderGutter(); renderCosts(); schedule(150); });
source.addEventListener("scroll", syncScroll);
source.addEventListener("keydown", (e) => {
  if (e.key === "Tab" && !e.shiftKey && !e.ctrlKey && !e.metaKey && !e.altKey) {
    e.preventDefault();
    document.execCommand("insertText", false, "    ");
  } else if (e.key === "Enter" && (e.ctrlKey || e.metaKey)) {
    e.preventDefault();
    schedule(0);
  }
});
for (const id of ["object", "resolution", "spp", "profile"]) $(id).addEventListener("change", () => schedule(0));
$("reset-all").addEventListener("click", () => { state.touched = {}; state.paramsKey = ""; buildControls(state.params); schedule(0); });
$("download").addEventListener("click", () => {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([source.value], { type: "text/plain" }));
  a.download = state.file;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
});
$("example").addEventListener("change", () => {
  const name = $("example").value;
  if (!name) return;
  api("api/example/" + encodeURIComponent(name)).then((e) => {
    state.touched = {};
    loadSource(name + ".sl", e.source);
  }).catch((e) => { $("status").textContent = "cannot load " + name + ": " + e.message; });
});

api("api/start").then((s) => {
  state.limits = s.limits;
  for (const opt of [...$("resolution").options]) if (+opt.value > s.limits.max_side) opt.remove();
  for (const opt of [...$("spp").options]) if (+opt.value > s.limits.max_spp) opt.remove();
  for (const name of s.examples) {
    const o = document.createElement("option");
    o.value = o.textContent = name;
    $("example").append(o);
  }
  document.title = `${s.file} · Mortar preview`;
  // The scene is slrender's (--light, --camera, --look-at, --fov, --environment, --displacement).
  const sc = s.scene, v = (xs) => "(" + xs.map(fmt).join(", ") + ")";
  $("scene").textContent = `lights ${sc.lights.join(", ")} · camera ${v(sc.camera)} → ${v(sc.look_at)}, fov ${fmt(sc.fov)}°` +
    (sc.displacement ? ` · displacement ${sc.displacement}` : "") + (sc.environment ? ` · environment ${sc.environment}` : "");
  loadSource(s.file, s.source);
}).catch((e) => { $("status").textContent = "cannot reach slrender: " + e.message; });
