// The map as SVG: the occupancy grid or a blank grid, regions, sketches, the program's steps and runs.
// SVG user units are map metres with y flipped (u, v) = (x, -y), so the map's y grows upward.

import {centroid, pointInPolygon, regionOf} from "./model.js";

const NS = "http://www.w3.org/2000/svg";
const COLOURS = ["#4e79a7", "#f28e2b", "#59a14f", "#b07aa1", "#76b7b2", "#edc948", "#9c755f", "#ff9da7", "#86bcb6", "#bab0ac"];
export const SKETCH_COLOURS = ["#1f4e9c", "#c0392b", "#1e8449", "#7d3c98", "#b9770e", "#117a65"];

export function regionColour(index) { return COLOURS[index % COLOURS.length]; }

function el(tag, attrs = {}, parent = null) {
  const node = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (parent) parent.appendChild(node);
  return node;
}

const round = (v, digits = 3) => Number(v.toFixed(digits));
const pts = points => points.map(([x, y]) => `${x},${-y}`).join(" ");

export class MapView {
  constructor(svg, app) {
    this.svg = svg;
    this.app = app;
    this.view = [0, -14, 20, 14];  // u, v, width, height
    this.drag = null;
    this.draft = [];  // polygon corners being placed
    this.overlay = null;  // {kind: "steps"|"trace", ...}
    svg.addEventListener("pointerdown", e => this.down(e));
    svg.addEventListener("pointermove", e => this.move(e));
    svg.addEventListener("pointerup", e => this.up(e));
    svg.addEventListener("dblclick", e => { if (this.app.tool === "poly") { e.preventDefault(); this.closeDraft(); } });
    svg.addEventListener("wheel", e => { e.preventDefault(); this.zoom(e.deltaY < 0 ? 0.8 : 1.25, this.toWorld(e)); },
                         {passive: false});
    new ResizeObserver(() => this.render()).observe(svg);
  }

  // ------------------------------------------------------------ coordinates

  toWorld(e) {
    const p = this.svg.createSVGPoint();
    p.x = e.clientX; p.y = e.clientY;
    const q = p.matrixTransform(this.svg.getScreenCTM().inverse());
    return [q.x, -q.y];
  }

  // Client (screen) coordinates of a map point: what a test's mouse moves to.
  toScreen(x, y) {
    const p = this.svg.createSVGPoint();
    p.x = x; p.y = -y;
    const q = p.matrixTransform(this.svg.getScreenCTM());
    return [q.x, q.y];
  }

  metresPerPixel() {
    const box = this.svg.getBoundingClientRect();
    if (!box.width || !box.height) return this.view[2] / 800;
    return Math.max(this.view[2] / box.width, this.view[3] / box.height);
  }

  snap([x, y]) {
    const s = this.app.snap;
    if (!(s > 0)) return [round(x), round(y)];
    return [round(Math.round(x / s) * s), round(Math.round(y / s) * s)];
  }

  // ------------------------------------------------------------ view

  worldBounds() {
    const c = this.app.case;
    const info = this.app.mapInfo();
    if (info) {
      const [x0, y0] = info.origin;
      return [x0, y0, x0 + info.width * info.resolution, y0 + info.height * info.resolution];
    }
    return [0, 0, c.grid.width, c.grid.height];
  }

  contentBounds() {
    const c = this.app.case;
    const info = this.app.mapInfo();
    let b = info ? (info.bounds || this.worldBounds()) : this.worldBounds();
    for (const r of c.regions) for (const [x, y] of r.polygon || []) b = [Math.min(b[0], x), Math.min(b[1], y), Math.max(b[2], x), Math.max(b[3], y)];
    return b;
  }

  fit() {
    const [x0, y0, x1, y1] = this.contentBounds();
    const m = Math.max(x1 - x0, y1 - y0) * 0.04 + 0.5;
    this.view = [x0 - m, -(y1 + m), x1 - x0 + 2 * m, y1 - y0 + 2 * m];
    this.render();
  }

  zoom(factor, centre) {
    const [u, v, w, h] = this.view;
    const [cx, cy] = centre ? [centre[0], -centre[1]] : [u + w / 2, v + h / 2];
    this.view = [cx - (cx - u) * factor, cy - (cy - v) * factor, w * factor, h * factor];
    this.render();
  }

  // ------------------------------------------------------------ drawing

  render() {
    const svg = this.svg;
    svg.setAttribute("viewBox", this.view.join(" "));
    svg.setAttribute("preserveAspectRatio", "xMidYMid meet");
    svg.replaceChildren();
    this.k = this.metresPerPixel();
    this.defs();
    this.drawBackground();
    this.drawRegions();
    this.drawSketches();
    this.drawOverlay();
    this.drawDraft();
  }

  defs() {
    const defs = el("defs", {}, this.svg);
    const hatch = el("pattern", {id: "hatch", width: 8 * this.k, height: 8 * this.k, patternUnits: "userSpaceOnUse",
                                 patternTransform: "rotate(45)"}, defs);
    el("rect", {width: 8 * this.k, height: 8 * this.k, fill: "rgba(192,57,43,.12)"}, hatch);
    el("line", {x1: 0, y1: 0, x2: 0, y2: 8 * this.k, stroke: "#c0392b", "stroke-width": 2.5 * this.k}, hatch);
  }

  drawBackground() {
    const [x0, y0, x1, y1] = this.worldBounds();
    const info = this.app.mapInfo();
    if (info) {
      el("image", {href: `/api/maps/image?image=${encodeURIComponent(info.image)}`, x: x0, y: -y1, width: x1 - x0,
                   height: y1 - y0, preserveAspectRatio: "none", "image-rendering": "pixelated"}, this.svg);
    } else {
      el("rect", {x: x0, y: -y1, width: x1 - x0, height: y1 - y0, fill: "#fff"}, this.svg);
    }
    this.drawGrid([x0, y0, x1, y1], !info);
  }

  drawGrid([x0, y0, x1, y1], strong) {
    let step = this.app.snap > 0 ? this.app.snap : 1;
    while (step / this.k < 8) step *= 2;
    const [u, v, w, h] = this.view;
    const gx0 = Math.max(x0, u), gx1 = Math.min(x1, u + w), gy0 = Math.max(y0, -(v + h)), gy1 = Math.min(y1, -v);
    if (gx1 <= gx0 || gy1 <= gy0) return;
    const g = el("g", {opacity: strong ? 1 : 0.45}, this.svg);
    const major = v0 => Math.abs(v0 / (step * 5) - Math.round(v0 / (step * 5))) < 1e-6;
    for (let x = Math.ceil(gx0 / step) * step; x <= gx1 + 1e-9; x += step) {
      el("line", {x1: x, y1: -gy0, x2: x, y2: -gy1, class: "gridline" + (major(x) ? " major" : "")}, g);
    }
    for (let y = Math.ceil(gy0 / step) * step; y <= gy1 + 1e-9; y += step) {
      el("line", {x1: gx0, y1: -y, x2: gx1, y2: -y, class: "gridline" + (major(y) ? " major" : "")}, g);
    }
  }

  drawRegions() {
    const c = this.app.case;
    const g = el("g", {}, this.svg);
    const font = 12 * this.k;
    c.regions.forEach((r, i) => {
      if (!r.polygon) return;
      const selected = this.app.selectedRegion === i;
      el("polygon", {points: pts(r.polygon), fill: regionColour(i), stroke: regionColour(i), "data-region": i,
                     class: "region" + (r.avoid ? " avoid" : "") + (selected ? " selected" : "")}, g);
    });
    c.regions.forEach((r, i) => {
      if (r.polygon) this.drawLabel(g, r, font);
    });
    const sel = c.regions[this.app.selectedRegion];
    if (sel && sel.polygon && this.app.tool === "select") {
      const s = 7 * this.k;
      sel.polygon.forEach(([x, y], j) => el("rect", {x: x - s / 2, y: -y - s / 2, width: s, height: s, class: "handle",
                                                      "data-vertex": j}, g));
    }
  }

  // A region's name (and objects) near the top inside it; an avoid region's just above it.
  drawLabel(g, r, font) {
    const [cx, cy] = centroid(r.polygon);
    const ys = r.polygon.map(p => p[1]);
    const [top, bottom] = [Math.max(...ys), Math.min(...ys)];
    const objects = this.app.objectsText(r);
    const lines = objects ? 2.2 : 1.1;
    let y = top - font * 1.1;
    if (r.avoid) y = top + font * 0.5 + (objects ? font : 0);
    else if (top - bottom < font * (lines + 2.4)) y = cy + font * 0.4;
    const text = (dy, size, cls, content) => {
      const t = el("text", {x: cx, y: -y + dy, "font-size": size, "text-anchor": "middle", class: cls,
                            "stroke-width": 3 * this.k, "pointer-events": "none"}, g);
      t.textContent = content;
    };
    text(0, font, "region-label" + (r.avoid ? " avoid-label" : ""), r.name + (r.avoid ? " (avoid)" : ""));
    if (objects) text(font * 1.1, font * 0.85, "region-objects", objects);
  }

  sketchPoints(sketch) {
    if (!sketch) return [];
    if (sketch.polyline) return sketch.polyline;
    return sketch.regions.map(name => regionOf(this.app.case, name)).filter(r => r && r.polygon).map(r => centroid(r.polygon));
  }

  drawSketches() {
    const g = el("g", {}, this.svg);
    this.app.case.recordings.forEach((rec, i) => {
      const points = this.sketchPoints(rec.sketch);
      if (!points.length) return;
      const colour = SKETCH_COLOURS[i % SKETCH_COLOURS.length];
      const faded = this.app.selectedRecording !== i;
      el("polyline", {points: pts(points), stroke: colour, class: "sketch" + (faded ? " faded" : ""),
                      "stroke-dasharray": rec.sketch.regions ? `${6 * this.k} ${4 * this.k}` : "none"}, g);
      const [sx, sy] = points[0];
      el("circle", {cx: sx, cy: -sy, r: 4.5 * this.k, fill: colour, opacity: faded ? 0.4 : 1}, g);
      if (points.length > 1) this.arrowHead(g, points[points.length - 2], points[points.length - 1], colour, faded);
    });
  }

  arrowHead(g, [ax, ay], [bx, by], colour, faded) {
    const len = Math.hypot(bx - ax, by - ay) || 1;
    const [dx, dy] = [(bx - ax) / len, (by - ay) / len];
    const s = 11 * this.k;
    const corner = sign => [bx - dx * s + sign * dy * s * 0.5, by - dy * s - sign * dx * s * 0.5];
    el("polygon", {points: pts([[bx, by], corner(1), corner(-1)]), fill: colour, opacity: faded ? 0.4 : 1}, g);
  }

  // Where a program location is drawn: its region's centre (an object is drawn in its region).
  placeOf(location) {
    const r = regionOf(this.app.case, location, this.app.created());
    return r && r.polygon ? centroid(r.polygon) : null;
  }

  drawOverlay() {
    const o = this.overlay;
    if (!o) return;
    const g = el("g", {"pointer-events": "none"}, this.svg);
    if (o.kind === "steps") this.drawSteps(g, o.steps);
    if (o.kind === "trace") this.drawTrace(g, o.locations);
  }

  // Numbered circles at the centre of each step's region, side by side when several share one.
  drawSteps(g, steps) {
    const r = 9 * this.k;
    const byPlace = new Map();
    for (const step of steps) {
      const place = this.placeOf(step.location);
      if (!place) continue;
      const key = place.join(",");
      if (!byPlace.has(key)) byPlace.set(key, {place, steps: []});
      byPlace.get(key).steps.push(step);
    }
    for (const {place, steps: here} of byPlace.values()) {
      here.forEach((step, n) => {
        const [x, y] = [place[0] + (n - (here.length - 1) / 2) * 2.4 * r, place[1]];
        el("circle", {cx: x, cy: -y, r, class: "step-dot"}, g);
        const t = el("text", {x, y: -y, "font-size": (step.label.length > 2 ? 9 : 11) * this.k, class: "step-num"}, g);
        t.textContent = step.label;
      });
    }
  }

  drawTrace(g, locations) {
    const points = locations.map(l => this.placeOf(l)).filter(Boolean);
    if (!points.length) return;
    if (points.length > 1) el("polyline", {points: pts(points), class: "trace"}, g);
    const [x, y] = points[points.length - 1];
    el("circle", {cx: x, cy: -y, r: 7 * this.k, class: "robot"}, g);
  }

  drawDraft() {
    if (this.drag && this.drag.kind === "rect" && this.drag.to) {
      const [a, b] = [this.drag.from, this.drag.to];
      el("rect", {x: Math.min(a[0], b[0]), y: -Math.max(a[1], b[1]), width: Math.abs(a[0] - b[0]),
                  height: Math.abs(a[1] - b[1]), class: "preview"}, this.svg);
    }
    if (this.draft.length) {
      const line = this.pointer ? [...this.draft, this.pointer] : this.draft;
      el("polyline", {points: pts(line), class: "preview", fill: "none"}, this.svg);
      for (const [x, y] of this.draft) el("circle", {cx: x, cy: -y, r: 3.5 * this.k, class: "handle"}, this.svg);
    }
    if (this.drag && this.drag.kind === "sketch") {
      el("polyline", {points: pts(this.drag.points), class: "sketch", stroke: "#1f4e9c"}, this.svg);
    }
  }

  // ------------------------------------------------------------ editing

  regionAt(p) {
    const regions = this.app.case.regions;
    for (let i = regions.length - 1; i >= 0; i--) if (regions[i].polygon && pointInPolygon(p, regions[i].polygon)) return i;
    return null;
  }

  down(e) {
    if (e.button !== 0 && e.button !== 1) return;
    this.svg.setPointerCapture(e.pointerId);
    const p = this.toWorld(e);
    const tool = e.button === 1 ? "pan" : this.app.tool;
    const target = e.target.dataset || {};
    if (tool === "select" && target.vertex !== undefined) {
      this.drag = {kind: "vertex", index: Number(target.vertex)};
    } else if (tool === "select" && target.region !== undefined) {
      const i = Number(target.region);
      this.app.selectRegion(i);
      this.drag = {kind: "move", index: i, from: this.snap(p), original: this.app.case.regions[i].polygon.map(q => [...q])};
    } else if (tool === "select" || tool === "pan") {
      if (tool === "select") this.app.selectRegion(null);
      this.drag = {kind: "pan", from: [e.clientX, e.clientY], view: [...this.view]};
    } else if (tool === "rect") {
      this.drag = {kind: "rect", from: this.snap(p), to: null};
    } else if (tool === "poly") {
      this.addCorner(this.snap(p), e);
    } else if (tool === "sketch") {
      this.app.ensureRecording();
      this.drag = {kind: "sketch", points: [[round(p[0], 2), round(p[1], 2)]], last: [e.clientX, e.clientY]};
    } else if (tool === "regions") {
      const i = this.regionAt(p);
      if (i !== null) this.app.appendRegionToSketch(this.app.case.regions[i].name);
    }
  }

  move(e) {
    const p = this.toWorld(e);
    const d = this.drag;
    if (this.app.tool === "poly" && this.draft.length) { this.pointer = this.snap(p); this.render(); }
    if (!d) return;
    if (d.kind === "vertex") {
      this.app.case.regions[this.app.selectedRegion].polygon[d.index] = this.snap(p);
    } else if (d.kind === "move") {
      const q = this.snap(p);
      const [dx, dy] = [q[0] - d.from[0], q[1] - d.from[1]];
      this.app.case.regions[d.index].polygon = d.original.map(([x, y]) => [round(x + dx), round(y + dy)]);
    } else if (d.kind === "pan") {
      const k = this.metresPerPixel();
      this.view = [d.view[0] - (e.clientX - d.from[0]) * k, d.view[1] - (e.clientY - d.from[1]) * k, d.view[2], d.view[3]];
    } else if (d.kind === "rect") {
      d.to = this.snap(p);
    } else if (d.kind === "sketch") {
      if (Math.hypot(e.clientX - d.last[0], e.clientY - d.last[1]) < 3) return;
      d.points.push([round(p[0], 2), round(p[1], 2)]);
      d.last = [e.clientX, e.clientY];
    }
    this.render();
  }

  up(e) {
    const d = this.drag;
    this.drag = null;
    if (!d) return;
    if (d.kind === "vertex" || (d.kind === "move" && d.original.some((q, j) => q[0] !== this.app.case.regions[d.index].polygon[j][0] || q[1] !== this.app.case.regions[d.index].polygon[j][1]))) {
      this.app.changed("world");
    } else if (d.kind === "rect" && d.to) {
      const [a, b] = [d.from, d.to];
      const [x0, x1, y0, y1] = [Math.min(a[0], b[0]), Math.max(a[0], b[0]), Math.min(a[1], b[1]), Math.max(a[1], b[1])];
      if (x1 - x0 > 1e-6 && y1 - y0 > 1e-6) this.app.addRegion([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]);
    } else if (d.kind === "sketch") {
      this.app.setSketch({polyline: d.points});
    }
    this.render();
  }

  addCorner(q, e) {
    if (this.draft.length >= 3) {
      const [fx, fy] = this.toScreen(...this.draft[0]);
      if (Math.hypot(e.clientX - fx, e.clientY - fy) < 10) { this.closeDraft(); return; }
    }
    const last = this.draft[this.draft.length - 1];
    if (!last || last[0] !== q[0] || last[1] !== q[1]) this.draft.push(q);
    this.render();
  }

  closeDraft() {
    const corners = this.draft;
    this.draft = [];
    this.pointer = null;
    if (corners.length >= 3) this.app.addRegion(corners);
    this.render();
  }

  cancelDraft() {
    this.draft = [];
    this.pointer = null;
    this.drag = null;
    this.render();
  }
}
