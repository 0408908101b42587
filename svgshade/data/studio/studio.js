// svgshade studio: the page. Plain JavaScript, no build step, nothing fetched from elsewhere.
// Everything the page knows comes from the server over one WebSocket (svgshade/apps/studio_server.py);
// coordinates are the drawing's root user units, as in the job file.
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";
const TOKEN = document.querySelector('meta[name="svgshade-token"]').content;
const $ = (id) => document.getElementById(id);
// A press that moves less than this many screen pixels is a click, not a drag.
const CLICK_SLOP = 4;
// Playback speed, frames a second.
const PLAY_FPS = 8;

const state = {
  session: null, // the server's summary: frames, keys, states, names, ...
  view: null, // the frame on show: its light and shades
  frame: 1,
  selected: null, // the selected shade's or shadow's name
  box: null, // the part of the drawing on show: [x, y, width, height]
  playing: null,
};
// What tests and the status line read: how long relights took, from sending the light to
// the shades being in the page.
window.svgshadeStats = { relights: [], lastRelightMs: null, replies: 0 };

// ------------------------------------------------------------------ the connection

const socket = new WebSocket(`ws://${location.host}/live?token=${encodeURIComponent(TOKEN)}`);
const waiting = new Map();
let nextId = 1;

function ask(op, fields = {}) {
  const id = nextId++;
  socket.send(JSON.stringify({ id, op, frame: state.frame, ...fields }));
  return new Promise((resolve) => waiting.set(id, resolve));
}

socket.addEventListener("message", (event) => {
  const reply = JSON.parse(event.data);
  const resolve = waiting.get(reply.id);
  waiting.delete(reply.id);
  if (resolve) resolve(reply);
});
socket.addEventListener("close", () => say("the studio has stopped (reload when it runs again)", true));
socket.addEventListener("open", async () => {
  const reply = await ask("hello");
  take(reply);
  fitDrawing();
});

// Apply a reply: the session summary and the view it carries, or its error in place. A
// relight (``live``) changes only the shades and the light: nothing else is redrawn.
function take(reply, where = null, live = false) {
  window.svgshadeStats.replies += 1;
  if (reply.session) state.session = reply.session;
  if (reply.view) {
    state.view = reply.view;
    state.frame = reply.view.frame;
  }
  if (!reply.ok) {
    say(reply.error, true);
    showBubble(reply.error, where);
  } else {
    hideBubble();
    // An earlier error is over once an action succeeds: it does not stay in the header.
    if ($("message").classList.contains("error")) say("");
  }
  if (live && reply.ok) {
    drawShades();
    drawLight();
  } else {
    draw();
  }
  return reply;
}

function say(text, isError = false) {
  const box = $("message");
  box.textContent = text;
  box.classList.toggle("error", isError);
}

// ------------------------------------------------------------------ drawing the page

function draw() {
  if (!state.session || !state.view) return;
  const s = state.session;
  $("job").textContent = s.job;
  $("safe").checked = s.safe_mode;
  $("cast").checked = s.cast_shadows;
  $("creases").checked = s.creases;
  $("parts").checked = s.parts;
  $("palette").checked = s.palette;
  for (const box of document.querySelectorAll("#tone-boxes input")) {
    box.checked = s.tones.includes(box.dataset.tone);
    box.disabled = box.dataset.tone === "rim" && !s.rim_light;
  }
  const [x, y, w, h] = s.viewbox;
  const image = $("drawing");
  const href = `frame/${state.frame}.svg?token=${encodeURIComponent(TOKEN)}`;
  if (image.getAttribute("href") !== href) image.setAttribute("href", href);
  for (const [name, value] of [["x", x], ["y", y], ["width", w], ["height", h]]) image.setAttribute(name, value);
  drawShades();
  drawMarks();
  drawNames();
  drawLight();
  drawFrames();
}

function drawShades() {
  const group = $("shades");
  const shown = new Map([...group.children].map((p) => [p.dataset.name, p]));
  for (const shade of state.view.shades) {
    let path = shown.get(shade.name);
    shown.delete(shade.name);
    if (!path) {
      path = document.createElementNS(SVG_NS, "path");
      path.dataset.name = shade.name;
      path.setAttribute("class", "shade");
      path.setAttribute("fill-rule", "nonzero");
      path.setAttribute("pointer-events", "none");
      group.appendChild(path);
    }
    // In palette paint the pieces paint the shade (drawn with the tones): its overlay is not
    // filled, and keeps its outline.
    const painted = shade.pieces && shade.pieces.length;
    path.setAttribute("d", shade.d);
    path.setAttribute("fill", painted ? "none" : shade.color);
    path.setAttribute("fill-opacity", shade.opacity);
    path.dataset.status = shade.status || "";
  }
  for (const stale of shown.values()) stale.remove();
  drawTones();
  drawPalette();
}

// One of a shade's tones (or, in palette paint, a piece of one) over it, as the page draws it.
function tonePath(shade, tone, d, fill, opacity) {
  const path = svgElement("path", { d, "fill-rule": "nonzero", "pointer-events": "none", fill, "fill-opacity": opacity });
  path.dataset.name = shade.name;
  path.dataset.tone = tone;
  return path;
}

// In palette paint, every tone's pieces, each opaque in its paint's tone colour (a piece over
// a paint that is no flat colour keeps the shade's overlay), shadow first, as the writer orders them.
function drawPieces(group, shade) {
  for (const piece of shade.pieces) {
    if (!piece.d) continue;
    const path = tonePath(shade, piece.tone, piece.d, piece.colour || shade.color, piece.colour ? 1 : shade.opacity);
    path.dataset.base = piece.base;
    path.setAttribute("class", "piece");
    group.appendChild(path);
  }
}

// The palette panel: each paint under this frame's shades, with its tones' colours as this
// frame paints them; picking a colour sets that paint's tone in the job's palette.
const PANEL_TONES = ["shadow", "shadow2", "highlight", "rim"];
function drawPalette() {
  const panel = $("palette-panel");
  panel.hidden = !state.session.palette;
  if (panel.hidden) return;
  const paints = new Map();
  for (const shade of state.view.shades) {
    for (const piece of shade.pieces || []) {
      // A glazed piece's colour has the artist's glazes over it: not the paint's tone colour.
      if (!piece.colour || piece.glazed || !/^#[0-9a-f]{6}$/.test(piece.base)) continue;
      if (!paints.has(piece.base)) paints.set(piece.base, {});
      paints.get(piece.base)[piece.tone] = piece.colour;
    }
  }
  const body = panel.querySelector("tbody");
  if (body.contains(document.activeElement)) return; // a colour being picked: keep its input
  body.replaceChildren();
  for (const [base, tones] of [...paints].sort()) {
    const row = document.createElement("tr");
    row.dataset.paint = base;
    const name = document.createElement("td");
    const swatch = document.createElement("span");
    swatch.className = "swatch";
    swatch.style.backgroundColor = base; // through the CSSOM: the page's policy refuses style attributes
    name.append(swatch, ` ${base}`);
    row.appendChild(name);
    for (const tone of PANEL_TONES) {
      const cell = document.createElement("td");
      if (tones[tone]) {
        const input = document.createElement("input");
        input.type = "color";
        input.value = tones[tone];
        input.dataset.tone = tone;
        input.title = `${tone} over ${base}`;
        input.addEventListener("change", async () =>
          take(await ask("palette", { paint: base, tone, colour: input.value })));
        cell.appendChild(input);
      }
      row.appendChild(cell);
    }
    body.appendChild(row);
  }
}

// A shade's further tones, over it, in the paint a run's overlay gives each (the server's).
function drawTones() {
  const group = $("tones");
  group.replaceChildren();
  for (const shade of state.view.shades) {
    if (shade.pieces && shade.pieces.length) {
      drawPieces(group, shade);
      continue;
    }
    for (const tone of shade.tones || []) {
      if (tone.d) group.appendChild(tonePath(shade, tone.tone, tone.d, tone.color, tone.opacity));
    }
  }
}

function unitsPerPixel() {
  const m = $("view").getScreenCTM();
  return m ? 1 / m.a : 1;
}

function drawMarks() {
  const group = $("marks");
  group.replaceChildren();
  const r = 6 * unitsPerPixel();
  for (const shade of state.view.shades) {
    if (!shade.points.length) continue;
    const mark = document.createElementNS(SVG_NS, "g");
    mark.dataset.name = shade.name;
    const classes = ["mark", shade.kind];
    if (shade.name === state.selected) classes.push("selected");
    if (shade.status === "lost") classes.push("lost");
    mark.setAttribute("class", classes.join(" "));
    if (shade.kind === "shadow") {
      const [a, b] = shade.points;
      mark.appendChild(svgElement("line", { x1: a[0], y1: a[1], x2: b[0], y2: b[1], "stroke-width": r / 3 }));
    }
    shade.points.forEach((p, end) => {
      const dot = svgElement("circle", { cx: p[0], cy: p[1], r, "stroke-width": r / 3 });
      dot.dataset.end = end;
      mark.appendChild(dot);
    });
    const label = svgElement("text", { x: shade.points[0][0] + 1.4 * r, y: shade.points[0][1] - 1.4 * r, "font-size": 2.2 * r });
    label.textContent = shade.name;
    mark.appendChild(label);
    group.appendChild(mark);
  }
}

function svgElement(tag, attributes) {
  const element = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attributes)) element.setAttribute(k, v);
  return element;
}

function drawNames() {
  const list = $("names");
  list.replaceChildren();
  const byName = new Map(state.view.shades.map((v) => [v.name, v]));
  for (const entry of state.session.names) {
    const view = byName.get(entry.name) || {};
    const item = document.createElement("li");
    item.dataset.name = entry.name;
    if (entry.name === state.selected) item.classList.add("selected");
    const name = document.createElement("span");
    name.className = "name";
    name.textContent = entry.name;
    name.addEventListener("click", () => select(entry.name));
    const status = document.createElement("span");
    status.className = "status";
    status.textContent = view.error ? "!" : view.status || "";
    status.title = view.error || "";
    const color = document.createElement("input");
    color.type = "color";
    color.value = entry.color;
    color.title = "Colour";
    const opacity = document.createElement("input");
    opacity.type = "range";
    opacity.min = 0;
    opacity.max = 1;
    opacity.step = 0.05;
    opacity.value = entry.opacity;
    opacity.title = "Opacity";
    const repaint = async () => take(await ask("paint", { name: entry.name, color: color.value, opacity: Number(opacity.value) }));
    color.addEventListener("change", repaint);
    opacity.addEventListener("change", repaint);
    const extras = [];
    if (entry.marking !== null && entry.marking !== undefined) {
      // A shade can be a marking painted on the form under it (an eye, a stripe): it casts no shadow.
      const marking = document.createElement("input");
      marking.type = "checkbox";
      marking.className = "marking";
      marking.checked = entry.marking;
      marking.title = "A marking painted on the form under it (an eye, a stripe): casts no shadow";
      marking.addEventListener("change", async () => take(await ask("marking", { name: entry.name, on: marking.checked })));
      const label = document.createElement("label");
      label.className = "marking";
      label.title = marking.title;
      label.append(marking, "marking");
      extras.push(label);
    }
    const remove = document.createElement("button");
    remove.textContent = "\u00d7";
    remove.title = "Delete";
    remove.addEventListener("click", async () => take(await ask("delete", { name: entry.name })));
    item.append(name, status, color, opacity, ...extras, remove);
    list.appendChild(item);
  }
}

function select(name) {
  state.selected = state.selected === name ? null : name;
  draw();
}

function drawFrames() {
  const s = state.session;
  $("animation").hidden = s.frames < 2;
  if (s.frames < 2) return;
  const scrub = $("scrub");
  scrub.max = s.frames;
  scrub.value = state.frame;
  $("frame-text").textContent = `frame ${state.frame} of ${s.frames}: ${state.view.state}`;
  const strip = $("strip");
  if (strip.children.length !== s.frames) {
    strip.replaceChildren();
    for (let n = 1; n <= s.frames; n++) {
      const button = document.createElement("button");
      button.textContent = n;
      button.addEventListener("click", () => show(n));
      strip.appendChild(button);
    }
  }
  [...strip.children].forEach((button, i) => {
    const n = i + 1;
    const classes = [s.states[i] || ""];
    if (n === state.frame) classes.push("current");
    if (s.keys.includes(n)) classes.push("key");
    if (s.approved.includes(n)) classes.push("approved");
    button.className = classes.join(" ");
    button.title = `frame ${n}: ${s.states[i] || "not carried yet"}${s.keys.includes(n) ? ", light key" : ""}`;
  });
  const waitingHere = s.safe_mode && state.frame === s.frontier && !s.approved.includes(state.frame) && state.frame > 1;
  $("review").hidden = !waitingHere;
}

async function show(frame) {
  state.frame = frame;
  take(await ask("view", { frame }));
}

// ------------------------------------------------------------------ the view: zoom and pan

function fitDrawing() {
  const [x, y, w, h] = state.session.viewbox;
  const m = 0.04 * Math.max(w, h);
  setBox([x - m, y - m, w + 2 * m, h + 2 * m]);
}

function setBox(box) {
  state.box = box;
  $("view").setAttribute("viewBox", box.join(" "));
  if (state.view) drawMarks();
}

function toDrawing(event) {
  const svg = $("view");
  const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(svg.getScreenCTM().inverse());
  return [Math.round(p.x * 100) / 100, Math.round(p.y * 100) / 100];
}

$("view").addEventListener("wheel", (event) => {
  event.preventDefault();
  const [px, py] = toDrawing(event);
  const factor = Math.exp(event.deltaY * 0.0015);
  const [x, y, w, h] = state.box;
  setBox([px - (px - x) * factor, py - (py - y) * factor, w * factor, h * factor]);
}, { passive: false });

// ------------------------------------------------------------------ clicks, drags and marks

let press = null;

$("view").addEventListener("pointerdown", (event) => {
  if (event.button !== 0 || !state.view) return;
  $("view").setPointerCapture(event.pointerId);
  const markElement = event.target.closest(".mark");
  press = {
    start: toDrawing(event), screen: [event.clientX, event.clientY], alt: event.altKey, pan: event.shiftKey,
    box: state.box, mark: markElement ? markElement.dataset.name : null,
    end: event.target.dataset.end !== undefined ? Number(event.target.dataset.end) : 0, moved: false,
  };
  if (press.mark && state.selected !== press.mark) select(press.mark);
});

$("view").addEventListener("pointermove", (event) => {
  if (!press) return;
  const dx = event.clientX - press.screen[0];
  const dy = event.clientY - press.screen[1];
  if (Math.hypot(dx, dy) > CLICK_SLOP) press.moved = true;
  if (press.pan) {
    const k = unitsPerPixel();
    const [x, y, w, h] = press.box;
    setBox([x - dx * k, y - dy * k, w, h]);
  } else if (press.mark && press.moved) {
    moveMarkPreview(press.mark, press.end, toDrawing(event));
  }
});

$("view").addEventListener("pointerup", async (event) => {
  if (!press) return;
  const p = press;
  press = null;
  const at = toDrawing(event);
  const where = [event.clientX, event.clientY];
  // Shift+click (no drag) adds the area under it to the selected shade's form, or takes
  // it out: one form of several areas. Shift+drag pans.
  if (p.pan) {
    if (!p.moved && state.selected) take(await ask("join", { name: state.selected, points: [at] }), where);
    return;
  }
  // A click on a rejected frame reseeds the selected shade there (safe mode).
  if (!p.moved && state.view.rejected && state.selected) {
    take(await ask("place", { name: state.selected, points: [at] }), where);
    return;
  }
  if (p.mark) {
    if (!p.moved) return; // a click on a mark selects it
    const view = state.view.shades.find((v) => v.name === p.mark);
    const points = view.points.map((q) => [...q]);
    points[p.end] = at;
    take(await ask("place", { name: p.mark, points }), where);
    return;
  }
  if (p.moved) {
    const reply = take(await ask("add", { kind: "shadow", points: [p.start, at] }), where);
    if (reply.ok) state.selected = reply.name;
    return;
  }
  const reply = take(await ask("add", { kind: p.alt ? "concave" : "seed", points: [at] }), where);
  if (reply.ok) {
    state.selected = reply.name;
    draw();
  }
});

function moveMarkPreview(name, end, at) {
  const mark = [...$("marks").children].find((m) => m.dataset.name === name);
  if (!mark) return;
  const dot = mark.querySelectorAll("circle")[end];
  dot.setAttribute("cx", at[0]);
  dot.setAttribute("cy", at[1]);
}

document.addEventListener("keydown", async (event) => {
  if (event.target.tagName === "INPUT") return;
  if ((event.key === "Delete" || event.key === "Backspace") && state.selected) {
    const name = state.selected;
    state.selected = null;
    take(await ask("delete", { name }));
  }
});

function showBubble(text, where) {
  const bubble = $("bubble");
  if (!where) return hideBubble();
  const stage = $("stage").getBoundingClientRect();
  bubble.textContent = text;
  bubble.style.left = `${where[0] - stage.left + 12}px`;
  bubble.style.top = `${where[1] - stage.top + 12}px`;
  bubble.hidden = false;
}

function hideBubble() {
  $("bubble").hidden = true;
}

// ------------------------------------------------------------------ the light and its sphere

function lightMode() {
  return state.view && state.view.light.point ? "point" : "sun";
}

// The unit vector toward the light, in the drawing's axes (x right, y down, z toward the viewer).
function towardLight(light) {
  if (light.sun) {
    const a = (light.sun.azimuth * Math.PI) / 180;
    const e = (light.sun.elevation * Math.PI) / 180;
    return [Math.cos(e) * Math.cos(a), -Math.cos(e) * Math.sin(a), Math.sin(e)];
  }
  const [x, y, w, h] = state.session.viewbox;
  const [px, py, pz] = light.point;
  const v = [px - (x + w / 2), py - (y + h / 2), pz];
  const n = Math.hypot(...v) || 1;
  return v.map((c) => c / n);
}

function drawLight() {
  const light = state.view.light;
  const mode = lightMode();
  document.querySelector(`input[name=light][value=${mode}]`).checked = true;
  $("sun-fields").hidden = mode !== "sun";
  $("point-fields").hidden = mode !== "point";
  $("behind-hint").hidden = mode !== "sun";
  if (light.sun) {
    setField("azimuth", light.sun.azimuth);
    setField("elevation", light.sun.elevation);
    $("behind").checked = light.sun.elevation < 0;
  } else {
    ["px", "py", "pz"].forEach((id, i) => setField(id, light.point[i]));
  }
  const text = light.sun
    ? `sun ${round(light.sun.azimuth)}\u00b0, ${round(light.sun.elevation)}\u00b0`
    : `point ${light.point.map(round).join(", ")}`;
  const timing = window.svgshadeStats.lastRelightMs === null ? "" : ` \u00b7 ${round(window.svgshadeStats.lastRelightMs)} ms`;
  const others = state.view.other_keys || [];
  const more = others.length ? ` + ${others.length} key light${others.length > 1 ? "s" : ""}` : "";
  $("light-text").textContent = text + more + timing;
  paintSphere([light, ...others].map(towardLight));
  drawOtherKeys(others);
}

// The further key lights' fields, one row each: a sun's azimuth and elevation, or a point
// light's x, y, z. A change moves that light on this frame, keyed as the first light is.
function drawOtherKeys(others) {
  const box = $("other-keys");
  if (box.children.length !== others.length || [...box.children].some((row, i) => row.dataset.kind !== kindOf(others[i]))) {
    box.replaceChildren(...others.map((light, index) => otherKeyRow(light, index)));
  }
  others.forEach((light, index) => {
    const values = light.sun ? [light.sun.azimuth, light.sun.elevation] : light.point;
    box.children[index].querySelectorAll("input").forEach((field, k) => {
      if (document.activeElement !== field) field.value = round(values[k]);
    });
  });
}

function kindOf(light) {
  return light.sun ? "sun" : "point";
}

function otherKeyRow(light, index) {
  const row = document.createElement("div");
  row.className = "row";
  row.dataset.kind = kindOf(light);
  row.dataset.index = index;
  const names = light.sun ? ["azimuth", "elevation"] : ["x", "y", "z"];
  row.append(`key ${index + 2}`);
  for (const name of names) {
    const label = document.createElement("label");
    const field = document.createElement("input");
    field.type = "number";
    field.step = "1";
    field.dataset.field = name;
    label.append(` ${name} `, field);
    row.append(label);
  }
  row.addEventListener("change", async () => {
    const values = [...row.querySelectorAll("input")].map((f) => Number(f.value));
    const moved = light.sun ? { sun: { azimuth: values[0], elevation: values[1] } } : { point: values };
    take(await ask("other_key", { index, light: moved }));
  });
  return row;
}

function setField(id, value) {
  const field = $(id);
  if (document.activeElement !== field) field.value = round(value);
}

function round(v) {
  return Math.round(v * 10) / 10;
}

// The paper's Figure 2: a sphere lit by the key lights (each a unit vector toward it), so its
// lit side faces them; the cel tone of the unlit side is where none of them reaches.
function paintSphere(keys) {
  const canvas = $("sphere");
  const g = canvas.getContext("2d");
  const size = canvas.width;
  const image = g.createImageData(size, size);
  const r = size / 2 - 2;
  for (let j = 0; j < size; j++) {
    for (let i = 0; i < size; i++) {
      const u = (i + 0.5 - size / 2) / r;
      const v = (j + 0.5 - size / 2) / r;
      const q = 1 - u * u - v * v;
      const k = 4 * (j * size + i);
      if (q < 0) continue; // transparent outside the disc
      const w = Math.sqrt(q);
      const lit = Math.max(0, ...keys.map((l) => u * l[0] + v * l[1] + w * l[2]));
      const shade = lit < 0.05 ? 0.22 : 0.3 + 0.7 * lit; // the unlit side in a flat cel tone
      image.data[k] = 250 * shade;
      image.data[k + 1] = 236 * shade;
      image.data[k + 2] = 200 * shade;
      image.data[k + 3] = 255;
    }
  }
  g.putImageData(image, 0, 0);
  // Each key light where it faces the sphere: the first filled, the further ones ringed (a
  // drag from one moves it); a light behind the drawing dashed, on the far side.
  keys.forEach((l, index) => {
    g.beginPath();
    g.arc(size / 2 + l[0] * r, size / 2 + l[1] * r, 3.5, 0, 2 * Math.PI);
    g.setLineDash(l[2] < 0 ? [2, 2] : []);
    g.lineWidth = 1.5;
    g.strokeStyle = "#2a2a3a";
    g.fillStyle = index === 0 ? "#ffffff" : "rgba(255,255,255,0.25)";
    g.fill();
    g.stroke();
  });
  g.setLineDash([]);
}

// Where on the sphere a pointer event is, in its unit disc (x right, y down).
function onSphere(event) {
  const rect = $("sphere").getBoundingClientRect();
  const r = rect.width / 2 - 2;
  return [(event.clientX - rect.left - rect.width / 2) / r, (event.clientY - rect.top - rect.height / 2) / r];
}

// Which key light a drag on the sphere moves: the one whose point on it is nearest the
// pointer (null: the first; else the further key's index), so every light can be dragged.
function keyUnder(event) {
  const [u, v] = onSphere(event);
  const lights = [state.view.light, ...(state.view.other_keys || [])];
  let best = 0;
  let nearest = Infinity;
  lights.forEach((light, index) => {
    const l = towardLight(light);
    const d = Math.hypot(l[0] - u, l[1] - v);
    if (d < nearest) [best, nearest] = [index, d];
  });
  return best === 0 ? null : best - 1;
}

// A drag on the sphere: the point under the pointer is the one facing the light, moved as
// the light it moves is (a sun or a point light; behind the drawing if it was).
function lightFromSphere(event, current = state.view.light) {
  let [u, v] = onSphere(event);
  const n = Math.hypot(u, v);
  if (n > 1) {
    u /= n;
    v /= n;
  }
  const w = Math.sqrt(Math.max(0, 1 - u * u - v * v));
  if (current.sun) {
    let azimuth = (Math.atan2(-v, u) * 180) / Math.PI;
    if (azimuth < 0) azimuth += 360;
    // Behind: the same point of the sphere, on its far side (the light below the drawing's plane).
    const elevation = (Math.asin(w) * 180) / Math.PI;
    const behind = current === state.view.light ? $("behind").checked : current.sun.elevation < 0;
    return { sun: { azimuth: round(azimuth), elevation: round(behind ? -elevation : elevation) } };
  }
  const [x, y, bw, bh] = state.session.viewbox;
  const [px, py, pz] = current.point;
  const c = [x + bw / 2, y + bh / 2];
  const distance = Math.hypot(px - c[0], py - c[1], pz) || Math.max(bw, bh);
  return { point: [c[0] + distance * u, c[1] + distance * v, Math.max(1, distance * w)].map(round) };
}

// Live relighting: one light in flight at a time; the newest waiting one goes next.
let lightInFlight = false;
let lightWaiting = null;

function sendLight(light, index = null) {
  lightWaiting = { light, index };
  if (!lightInFlight) pumpLight();
}

async function pumpLight() {
  if (!lightWaiting) return;
  const { light, index } = lightWaiting;
  lightWaiting = null;
  lightInFlight = true;
  const started = performance.now();
  const reply = index === null ? await ask("light", { light }) : await ask("other_key", { index, light });
  take(reply, null, true);
  requestAnimationFrame(() => {
    const ms = performance.now() - started;
    window.svgshadeStats.lastRelightMs = ms;
    window.svgshadeStats.relights.push({ ms, server: reply.view ? reply.view.ms : null });
    lightInFlight = false;
    if (!lightWaiting && !sphereDrag) draw(); // the light has settled: the lists and marks too
    pumpLight();
  });
}

let sphereDrag = false;
let sphereKey = null; // the light a drag on the sphere moves: null, the first; else a further key's index
function draggedLight() {
  return sphereKey === null ? state.view.light : state.view.other_keys[sphereKey];
}
$("sphere").addEventListener("pointerdown", (event) => {
  sphereDrag = true;
  sphereKey = keyUnder(event);
  $("sphere").setPointerCapture(event.pointerId);
  sendLight(lightFromSphere(event, draggedLight()), sphereKey);
});
$("sphere").addEventListener("pointermove", (event) => {
  if (sphereDrag) sendLight(lightFromSphere(event, draggedLight()), sphereKey);
});
$("sphere").addEventListener("pointerup", () => {
  sphereDrag = false;
  if (!lightInFlight) draw();
});

for (const id of ["azimuth", "elevation", "px", "py", "pz"]) {
  $(id).addEventListener("change", () => {
    if (lightMode() === "sun" || id === "azimuth" || id === "elevation") {
      sendLight({ sun: { azimuth: Number($("azimuth").value), elevation: Number($("elevation").value) } });
    } else {
      sendLight({ point: [Number($("px").value), Number($("py").value), Number($("pz").value)] });
    }
  });
}

// Behind, ticked or not: the sun mirrored through the drawing's plane (to 40 degrees when it
// lies in the plane, where mirroring would change nothing).
$("behind").addEventListener("change", () => {
  const sun = state.view.light.sun || { azimuth: 90, elevation: 40 };
  const away = Math.abs(sun.elevation) < 1 ? 40 : Math.abs(sun.elevation);
  sendLight({ sun: { azimuth: sun.azimuth, elevation: $("behind").checked ? -away : away } });
});

$("cast").addEventListener("change", async () => take(await ask("cast", { on: $("cast").checked })));
$("creases").addEventListener("change", async () => take(await ask("creases", { on: $("creases").checked })));
$("parts").addEventListener("change", async () => take(await ask("parts", { on: $("parts").checked })));
$("palette").addEventListener("change", async () => take(await ask("palette", { on: $("palette").checked })));

for (const box of document.querySelectorAll("#tone-boxes input")) {
  box.addEventListener("change", async () => {
    const tones = [...document.querySelectorAll("#tone-boxes input")].filter((b) => b.checked).map((b) => b.dataset.tone);
    take(await ask("tones", { tones }));
  });
}

for (const radio of document.querySelectorAll("input[name=light]")) {
  radio.addEventListener("change", () => {
    const [x, y, w, h] = state.session.viewbox;
    if (radio.value === "point") sendLight({ point: [round(x - 0.25 * w), round(y - 0.25 * h), round(Math.max(w, h))] });
    else sendLight({ sun: { azimuth: 135, elevation: 40 } });
  });
}

// ------------------------------------------------------------------ frames, safe mode, saving

$("scrub").addEventListener("input", () => show(Number($("scrub").value)));
$("key").addEventListener("click", async () => take(await ask("key")));
$("unkey").addEventListener("click", async () => take(await ask("unkey")));
$("safe").addEventListener("change", async () => take(await ask("safe", { on: $("safe").checked })));
$("accept").addEventListener("click", async () => take(await ask("accept")));
$("reject").addEventListener("click", async () => {
  take(await ask("reject"));
  say("rejected: select the shade to reseed, then click inside its area on this frame");
});
$("accept-rest").addEventListener("click", async () => take(await ask("accept_rest")));

$("play").addEventListener("click", async () => {
  if (state.playing) {
    state.playing = null;
    $("play").textContent = "\u25b6";
    return;
  }
  const run = {};
  state.playing = run;
  $("play").textContent = "\u275a\u275a";
  while (state.playing === run) {
    const started = performance.now();
    const next = state.frame >= state.session.frames ? 1 : state.frame + 1;
    await show(next);
    await new Promise((done) => setTimeout(done, Math.max(0, 1000 / PLAY_FPS - (performance.now() - started))));
  }
});

$("save").addEventListener("click", async () => {
  say("saving: writing the job and running it...");
  const reply = take(await ask("save"));
  if (reply.ok) {
    const s = reply.saved;
    const lost = s.lost.length ? `; ${s.lost.length} lost` : "";
    const folder = s.report.split("/").slice(-2, -1)[0];
    const outputs = `${s.outputs.length} output${s.outputs.length === 1 ? "" : "s"}`;
    say(`saved ${s.job.split("/").pop()}; wrote ${outputs} and report.json into ${folder}/${lost}`);
    $("message").title = `${s.job}\n${s.outputs.join("\n")}\n${s.report}`;
  }
});
