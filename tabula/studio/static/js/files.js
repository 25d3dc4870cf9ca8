// Opening, saving and uploading: cases, maps and domain files (methods of the page's App).

import {get, post} from "./api.js";
import {emptyCase, fromCaseJSON, toCaseJSON} from "./model.js";
import {h, renderProgram, renderSimulation, renderVerify} from "./panels.js";

const $ = id => document.getElementById(id);

export function download(data, name, type) {
  const blob = data instanceof Blob ? data : new Blob([data], {type});
  const a = h("a", {href: URL.createObjectURL(blob), download: name});
  document.body.append(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

function base64(buffer) {
  const bytes = new Uint8Array(buffer);
  let out = "";
  for (let i = 0; i < bytes.length; i += 0x8000) out += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(out);
}

export const fileMethods = {
  loadCase(data) {
    try {
      this.case = data ? fromCaseJSON(data) : emptyCase();
    } catch (err) {
      this.error(err);
      return;
    }
    const corners = this.case.regions.flatMap(r => r.polygon || []);
    if (!this.case.map && corners.length) {  // a blank grid large enough for the regions
      this.case.grid = {width: Math.max(20, Math.ceil(Math.max(...corners.map(p => p[0]))) + 1),
                        height: Math.max(14, Math.ceil(Math.max(...corners.map(p => p[1]))) + 1)};
    }
    $("blank-width").value = this.case.grid.width;
    $("blank-height").value = this.case.grid.height;
    this.selectedRegion = null;
    this.selectedRecording = this.case.recordings.length ? 0 : null;
    this.answer = null;
    this.synthesized = false;
    this.hints = null;
    this.view.overlay = null;
    this.fillMaps();
    $("domain-select").value = this.case.domain;
    renderProgram(this, null);
    renderVerify(this, null);
    renderSimulation(this, null);
    this.changed("load");
    this.view.fit();
    this.parse();
    if (this.case.map && !this.mapInfo()) this.error({message: `map.image: unknown map: upload it (got '${this.case.map.image}')`});
    else this.status(data ? `opened ${this.case.name}` : "a blank grid: draw regions, add a recording, then synthesize");
  },

  async openExample(select) {
    const name = select.value;
    select.value = "";
    if (!name) return;
    try {
      this.loadCase(await get(`/api/examples/${encodeURIComponent(name)}`));
    } catch (err) {
      this.error(err);
    }
  },

  async openCase(input) {
    const file = input.files[0];
    input.value = "";
    if (!file) return;
    try {
      this.loadCase(JSON.parse(await file.text()));
    } catch (err) {
      this.error({message: `case: ${err.message} (got '${file.name}')`});
    }
  },

  saveCase() {
    download(JSON.stringify(toCaseJSON(this.case), null, 2) + "\n", `${this.case.name}.json`, "application/json");
  },

  pickMap(image) {
    const info = this.maps.find(m => m.image === image);
    this.case.map = info ? {image: info.image, resolution: info.resolution, origin: info.origin} : null;
    this.fillMaps();
    this.view.fit();
    this.changed("world");
  },

  async uploadMap(input) {
    const files = [...input.files];
    input.value = "";
    const pgm = files.find(f => /\.pgm$/i.test(f.name));
    const yaml = files.find(f => /\.ya?ml$/i.test(f.name));
    if (!pgm || !yaml) { this.error({message: "map: pick both files of the map, its .yaml and its .pgm"}); return; }
    try {
      const info = await post("/api/maps", {name: pgm.name, yaml: await yaml.text(), pgm: base64(await pgm.arrayBuffer())});
      this.maps = (await get("/api/maps")).maps;
      this.pickMap(info.image);
      this.status(`map ${info.image}: ${info.width}×${info.height} pixels at ${info.resolution} m`, "ok");
    } catch (err) {
      this.error(err);
    }
  },

  async uploadDomain(input) {
    const file = input.files[0];
    input.value = "";
    if (!file) return;
    try {
      await post("/api/domains", await file.text(), {name: file.name});
      this.case.domain = file.name;
      this.fillDomains((await get("/api/domains")).domains);
      this.changed("world");
      this.status(`domain ${file.name} uploaded`, "ok");
    } catch (err) {
      this.error(err);
    }
  },
};
