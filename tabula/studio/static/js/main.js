// Tabula studio: the page's state and what its controls do. Every answer comes from the JSON API.

import {get, post} from "./api.js";
import {MapView} from "./canvas.js";
import {emptyCase, formatObjects, parseObjects, toCaseJSON, uniqueName} from "./model.js";
import {download, fileMethods} from "./files.js";
import {h, renderParse, renderProgram, renderRecordings, renderRegions, renderSimulation, renderVerify} from "./panels.js";

const $ = id => document.getElementById(id);

function debounce(fn, ms) {
  let timer = null;
  return (...args) => { clearTimeout(timer); timer = setTimeout(() => fn(...args), ms); };
}

const count = (n, word) => `${n} ${word}${n === 1 ? "" : "s"}`;

class App {
  constructor() {
    this.case = emptyCase();
    this.maps = [];
    this.snap = 0.5;
    this.tool = "rect";
    this.selectedRegion = null;
    this.selectedRecording = null;
    this.answer = null;
    this.synthesized = false;
    this.sim = {events: [], steps: 0};
    this.hints = null;
    this.seq = {synthesize: 0, parse: 0, sim: 0};
    this.token = (crypto.randomUUID ? crypto.randomUUID() : String(Math.random()).slice(2)).replace(/[^A-Za-z0-9_-]/g, "");
    this.view = new MapView($("canvas"), this);
    this.scheduleParse = debounce(() => this.parse(), 300);
    this.scheduleSynthesis = debounce(() => this.synthesize(true), 700);
    this.wire();
  }

  // ------------------------------------------------------------ wiring

  wire() {
    document.querySelectorAll("[data-tool]").forEach(b => b.addEventListener("click", () => this.setTool(b.dataset.tool)));
    document.querySelectorAll("[data-tab]").forEach(b => b.addEventListener("click", () => this.showTab(b.dataset.tab)));
    document.querySelectorAll("[data-export]").forEach(b => b.addEventListener("click", () => this.exportAs(b.dataset.export)));
    $("snap").addEventListener("change", e => { this.snap = Number(e.target.value) || 0; this.view.render(); });
    $("zoom-in").addEventListener("click", () => this.view.zoom(0.8));
    $("zoom-out").addEventListener("click", () => this.view.zoom(1.25));
    $("zoom-fit").addEventListener("click", () => this.view.fit());
    $("add-recording").addEventListener("click", () => this.addRecording());
    $("synthesize").addEventListener("click", () => this.synthesize());
    $("verify").addEventListener("click", () => this.verify());
    $("sim-step").addEventListener("click", () => { this.sim.steps = this.shownSteps() + 1; this.simulate(); });
    $("sim-run").addEventListener("click", () => { this.sim.steps = this.shownSteps() + 20; this.simulate(); });
    $("sim-reset").addEventListener("click", () => { this.sim = {events: [], steps: 0}; this.simulate(); });
    $("draw-pictures").addEventListener("click", () => this.drawPictures());
    $("case-new").addEventListener("click", () => this.loadCase(null));
    $("case-save").addEventListener("click", () => this.saveCase());
    $("case-open").addEventListener("change", e => this.openCase(e.target));
    $("map-upload").addEventListener("change", e => this.uploadMap(e.target));
    $("domain-upload").addEventListener("change", e => this.uploadDomain(e.target));
    $("example-select").addEventListener("change", e => this.openExample(e.target));
    $("map-select").addEventListener("change", e => this.pickMap(e.target.value));
    $("domain-select").addEventListener("change", e => { this.case.domain = e.target.value; this.changed("world"); });
    for (const id of ["blank-width", "blank-height"]) {
      $(id).addEventListener("change", () => {
        this.case.grid = {width: Number($("blank-width").value) || 20, height: Number($("blank-height").value) || 14};
        this.view.fit();
      });
    }
    window.addEventListener("keydown", e => this.key(e));
  }

  key(e) {
    if (["INPUT", "TEXTAREA", "SELECT"].includes(e.target.tagName)) return;
    if (e.key === "Escape") this.view.cancelDraft();
    else if (e.key === "Enter" && this.tool === "poly") this.view.closeDraft();
    else if ((e.key === "Delete" || e.key === "Backspace") && this.selectedRegion !== null) this.deleteRegion(this.selectedRegion);
    else {
      const tool = {v: "select", r: "rect", p: "poly", s: "sketch", c: "regions"}[e.key.toLowerCase()];
      if (tool && !e.ctrlKey && !e.metaKey && !e.altKey) this.setTool(tool);
    }
  }

  async start() {
    this.setTool("rect");
    this.showTab("regions");
    try {
      const [maps, domains, examples, initial] = await Promise.all(
        [get("/api/maps"), get("/api/domains"), get("/api/examples"), get("/api/initial")]);
      this.maps = maps.maps;
      this.fillMaps();
      this.fillDomains(domains.domains);
      $("example-select").append(...examples.examples.map(x => h("option", {value: x.name, title: x.description}, x.name)));
      this.loadCase(initial.case);
      document.body.dataset.ready = "1";
    } catch (err) {
      this.error(err);
    }
  }

  fillMaps() {
    $("map-select").replaceChildren(h("option", {value: ""}, "blank grid"),
      ...this.maps.map(m => h("option", {value: m.image}, m.image + (m.bundled ? "" : " (uploaded)"))));
    $("map-select").value = this.case.map ? this.case.map.image : "";
    $("blank-size").hidden = !!this.case.map;
  }

  fillDomains(domains) {
    $("domain-select").replaceChildren(...domains.map(d => h("option", {value: d.name, title: d.description}, d.name)));
    $("domain-select").value = this.case.domain;
  }

  // ------------------------------------------------------------ state the canvas asks for

  caseJSON() {
    return toCaseJSON(this.case);
  }

  mapInfo() {
    return this.case.map ? this.maps.find(m => m.image === this.case.map.image) || null : null;
  }

  created() {
    return this.answer && !this.answer.failed ? this.answer.recordings.flatMap(r => r.created) : [];
  }

  objectsText(region) {
    const made = this.created().filter(([, container]) => container === region.name).map(([name]) => `${name} (new)`);
    return [formatObjects(region.objects), ...made].filter(Boolean).join(", ");
  }

  // ------------------------------------------------------------ status and tabs

  status(text, state = "idle") {
    $("status").textContent = text;
    $("status").dataset.state = state;
  }

  error(err) {
    this.status("error: " + (err.message || String(err)), "error");
  }

  showTab(name) {
    document.querySelectorAll("[data-tab]").forEach(b => b.classList.toggle("active", b.dataset.tab === name));
    document.querySelectorAll(".tab").forEach(t => t.classList.toggle("shown", t.id === `tab-${name}`));
    this.tab = name;
    if (name === "pictures" && this.answer && !this.answer.failed) this.drawPictures();
  }

  setTool(tool) {
    this.tool = tool;
    document.querySelectorAll("[data-tool]").forEach(b => b.classList.toggle("active", b.dataset.tool === tool));
    $("canvas").setAttribute("class", `tool-${tool}`);
    const hints = {
      select: "drag a region to move it, a corner to reshape it, the floor to pan; Delete removes the selected region",
      rect: "drag to draw a rectangular region (corners snap to the grid)",
      poly: "click the corners; click the first corner again, double-click or press Enter to close; Esc cancels",
      sketch: "drag from where the robot starts through the regions in order (the selected recording)",
      regions: "click regions in order: the first is where the sketch starts",
    };
    $("hint").textContent = hints[tool];
    this.view.cancelDraft();
  }

  // ------------------------------------------------------------ editing

  changed(what) {
    renderRegions(this);
    renderRecordings(this);
    this.view.render();
    if (this.synthesized && $("auto").checked && this.ready()) this.scheduleSynthesis();
    else if (this.synthesized) this.status("edited: synthesize again to update the program", "idle");
    if (what === "world" && this.hints) this.scheduleParse();
  }

  ready() {
    return this.case.recordings.length > 0 && this.case.recordings.every(r => r.sketch);
  }

  selectRegion(i, render = true) {
    if (this.selectedRegion === i) return;
    this.selectedRegion = i;
    if (render) { renderRegions(this); this.view.render(); }
  }

  addRegion(polygon) {
    this.case.regions.push({name: uniqueName(this.case, "region"), polygon, avoid: false, objects: []});
    this.selectedRegion = this.case.regions.length - 1;
    this.showTab("regions");
    this.changed("world");
    const input = document.querySelector(`.region-item[data-index="${this.selectedRegion}"] .region-name`);
    if (input) { input.focus(); input.select(); }
  }

  renameRegion(i, name) {
    const old = this.case.regions[i].name;
    name = name.trim();
    if (!name) { this.status("error: world.regions[" + i + "].name: a region needs a name", "error"); renderRegions(this); return; }
    this.case.regions[i].name = name;
    for (const rec of this.case.recordings) {
      if (rec.sketch && rec.sketch.regions) rec.sketch.regions = rec.sketch.regions.map(r => r === old ? name : r);
    }
    this.changed("world");
  }

  setAvoid(i, avoid) { this.case.regions[i].avoid = avoid; this.changed("world"); }

  setObjects(i, text) {
    try {
      this.case.regions[i].objects = parseObjects(text);
      this.changed("world");
    } catch (err) {
      this.error({message: `world.regions[${i}].${err.message}`});
    }
  }

  deleteRegion(i) {
    this.case.regions.splice(i, 1);
    this.selectedRegion = null;
    this.changed("world");
  }

  ensureRecording() {
    if (this.selectedRecording === null || !this.case.recordings[this.selectedRecording]) this.addRecording(false);
  }

  addRecording(focus = true) {
    this.case.recordings.push({utterance: "", sketch: null});
    this.selectedRecording = this.case.recordings.length - 1;
    this.showTab("recordings");
    renderRecordings(this);
    this.view.render();
    if (focus) document.querySelector(`.recording-item[data-index="${this.selectedRecording}"] .utterance`).focus();
  }

  selectRecording(i) {
    if (this.selectedRecording === i) return;
    this.selectedRecording = i;
    renderRecordings(this);
    this.view.render();
    this.hints = null;
    this.parse();
  }

  setUtterance(i, text, commit) {
    this.case.recordings[i].utterance = text;
    this.selectedRecording = i;
    this.scheduleParse();
    if (commit) this.changed("recordings");
  }

  setSketch(sketch, i = this.selectedRecording) {
    if (i === null || !this.case.recordings[i]) return;
    this.case.recordings[i].sketch = sketch;
    this.changed("recordings");
  }

  appendRegionToSketch(name) {
    this.ensureRecording();
    const rec = this.case.recordings[this.selectedRecording];
    const regions = rec.sketch && rec.sketch.regions ? rec.sketch.regions : [];
    this.setSketch({regions: [...regions, name]});
  }

  moveRecording(i, delta) {
    const list = this.case.recordings;
    const j = i + delta;
    if (j < 0 || j >= list.length) return;
    [list[i], list[j]] = [list[j], list[i]];
    this.selectedRecording = j;
    this.changed("recordings");
  }

  removeRecording(i) {
    this.case.recordings.splice(i, 1);
    this.selectedRecording = this.case.recordings.length ? Math.min(i, this.case.recordings.length - 1) : null;
    this.changed("recordings");
  }

  listen(i) {
    const Speech = window.SpeechRecognition || window.webkitSpeechRecognition;
    const recognition = new Speech();
    recognition.lang = "en-US";
    recognition.onresult = e => { this.setUtterance(i, e.results[0][0].transcript, true); renderRecordings(this); };
    recognition.onerror = e => this.error({message: `speech: ${e.error}`});
    this.status("listening…", "busy");
    recognition.start();
  }

  // ------------------------------------------------------------ the library, through the API

  query(extra = {}) {
    return {backend: $("backend").value, time_limit: $("time-limit").value || "10", session: this.token, ...extra};
  }

  checkSketches() {
    const missing = this.case.recordings.findIndex(r => !r.sketch);
    if (!this.case.recordings.length) throw new Error("recordings: add a recording (an utterance and a sketch) first");
    if (missing >= 0) throw new Error(`recordings[${missing}].sketch: draw the sketch first (pick Sketch or Click regions)`);
  }

  async synthesize(auto = false) {
    const seq = ++this.seq.synthesize;
    try {
      this.checkSketches();
      this.status("synthesizing…", "busy");
      const answer = await post("/api/synthesize", toCaseJSON(this.case), this.query());
      if (seq !== this.seq.synthesize) return;
      this.answer = answer;
      document.body.dataset.answered = String(seq);
      this.synthesized = true;
      renderProgram(this, answer);
      const steps = answer.steps.flatMap(part => part.steps.map(s => ({location: s.location,
        label: answer.steps.length > 1 ? `${part.recording + 1}.${s.number}` : String(s.number)})));
      this.view.overlay = {kind: "steps", steps};
      this.view.render();
      if (answer.failed) this.status(answer.failed.message, "error");
      else this.status(`program: ${count(steps.length, "step")}` + (answer.warnings.length ? `, ${count(answer.warnings.length, "warning")}` : ""), "ok");
      if (!auto && this.tab !== "pictures") this.showTab("program");
      if (this.tab === "pictures") this.drawPictures();
      this.sim = {events: [], steps: 0};
      this.run = null;
      if (!answer.failed) this.simulate(false);
    } catch (err) {
      if (seq === this.seq.synthesize) { this.error(err); document.body.dataset.answered = String(seq); }
    }
  }

  async parse() {
    const rec = this.case.recordings[this.selectedRecording];
    const seq = ++this.seq.parse;
    if (!rec || !rec.utterance.trim()) { renderParse($("parse"), null); return; }
    try {
      const body = {utterance: rec.utterance, case: toCaseJSON(this.case, false)};
      const before = this.case.recordings[this.selectedRecording - 1];
      if (before && before.utterance.trim()) body.previous = before.utterance;  // pronouns may point into it
      const answer = await post("/api/parse", body);
      if (seq !== this.seq.parse) return;
      this.hints = answer.hints;
      renderParse($("parse"), answer.hints);
    } catch (err) {
      if (seq === this.seq.parse) this.error(err);
    }
  }

  async verify() {
    const properties = $("properties").value.split("\n").map(s => s.trim()).filter(Boolean);
    try {
      this.checkSketches();
      this.status("verifying…", "busy");
      const report = await post("/api/verify", {case: toCaseJSON(this.case), properties}, this.query());
      renderVerify(this, report);
      this.status(report.ok ? "verified: ok" : "verified: FAILS (see the Verify tab)", report.ok ? "ok" : "error");
    } catch (err) {
      renderVerify(this, null);
      this.error(err);
    }
  }

  showTrace(locations) {
    this.view.overlay = {kind: "trace", locations};
    this.view.render();
  }

  async simulate(show = true) {
    const seq = ++this.seq.sim;
    try {
      this.checkSketches();
      const run = await post("/api/simulate", {case: toCaseJSON(this.case), events: this.sim.events, steps: this.sim.steps},
                             this.query());
      if (seq !== this.seq.sim) return;
      this.run = run;
      renderSimulation(this, run);
      if (show) this.showTrace(run.steps.filter(s => s.kind !== "act").map(s => s.location));
    } catch (err) {
      if (seq === this.seq.sim) this.error(err);
    }
  }

  // Steps shown after the start (the step limit that shows the current run).
  shownSteps() {
    return this.run ? this.run.steps.length - 1 : 0;
  }

  // The event happens at the current choice: a trailing "nothing happens" that made the robot wait is replaced.
  simulateEvent(token) {
    if (this.run && this.run.end === "waiting") {
      while (this.sim.events.length && this.sim.events[this.sim.events.length - 1] === "-") this.sim.events.pop();
    }
    this.sim.events.push(token);
    this.sim.steps = this.shownSteps() + 1;
    this.simulate();
  }

  simulateScript(events, steps) {
    this.sim = {events: [...events], steps};
    this.showTab("simulate");
    this.simulate();
  }

  async drawPictures() {
    try {
      this.checkSketches();
      const body = toCaseJSON(this.case);
      const [map, program] = await Promise.all([
        post("/api/render", body, this.query({kind: "map", format: "svg"}), "blob"),
        post("/api/render", body, this.query({kind: "program", format: "svg"}), "blob")]);
      for (const [id, blob] of [["picture-map", map], ["picture-program", program]]) {
        const img = $(id);
        if (img.src) URL.revokeObjectURL(img.src);
        img.src = URL.createObjectURL(blob);
      }
    } catch (err) {
      this.error(err);
    }
  }

  async exportAs(format) {
    try {
      this.checkSketches();
      const blob = await post("/api/export", toCaseJSON(this.case), this.query({format}), "blob");
      const suffix = {json: ".json", dot: ".dot", svg: ".svg", yasmin: ".xml"}[format];
      download(blob, `${this.case.name}-program${suffix}`);
    } catch (err) {
      this.error(err);
    }
  }
}

Object.assign(App.prototype, fileMethods);

const app = new App();
window.tabulaStudio = app;
app.start();
