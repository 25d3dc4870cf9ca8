// The case being edited, and its tabula-case/1 JSON (docs/formats.md): regions with polygons and
// objects, recordings with an utterance and a sketch (a polyline or regions clicked in order).

export function emptyCase() {
  return {extra: {}, name: "untitled", domain: "home", map: null, grid: {width: 20, height: 14},
          regions: [], recordings: []};
}

function objectFromJSON(o) {
  if (typeof o === "string") return {name: o, objects: []};
  return {...o, objects: (o.objects || []).map(objectFromJSON)};
}

function objectToJSON(o) {
  const extra = Object.keys(o).filter(k => k !== "name" && k !== "objects" && !(k === "placed_by" && o[k] === "user"));
  if (!o.objects.length && !extra.length) return o.name;
  const out = {name: o.name};
  for (const k of extra) out[k] = o[k];
  if (o.objects.length) out.objects = o.objects.map(objectToJSON);
  return out;
}

// A tabula-case/1 case's JSON as the page edits it; other formats are refused with a one-line message.
export function fromCaseJSON(data) {
  if (!data || typeof data !== "object" || data.format !== "tabula-case/1") {
    throw new Error("format: the page opens tabula-case/1 cases (the API reads the original suite's too)" +
                    (data && data.format ? ` (got '${data.format}')` : ""));
  }
  const known = new Set(["format", "name", "domain", "map", "world", "recordings"]);
  const extra = {};
  for (const [k, v] of Object.entries(data)) if (!known.has(k)) extra[k] = v;
  const c = emptyCase();
  c.extra = extra;
  c.name = data.name || "untitled";
  c.domain = data.domain;
  c.map = data.map || null;
  c.regions = ((data.world || {}).regions || []).map(r => typeof r === "string"
    ? {name: r, polygon: null, avoid: false, objects: []}
    : {...r, polygon: r.polygon || null, avoid: !!r.avoid, objects: (r.objects || []).map(objectFromJSON)});
  c.recordings = (data.recordings || []).map(r => ({
    utterance: r.utterance || "",
    sketch: Array.isArray(r.sketch) ? {regions: [...r.sketch]} : (r.sketch ? {polyline: r.sketch.polyline} : null),
  }));
  return c;
}

function regionToJSON(r) {
  const out = {name: r.name};
  for (const [k, v] of Object.entries(r)) {
    if (!["name", "polygon", "avoid", "objects"].includes(k)) out[k] = v;
  }
  if (r.polygon) out.polygon = r.polygon;
  if (r.avoid) out.avoid = true;
  if (r.objects.length) out.objects = r.objects.map(objectToJSON);
  return out;
}

export function sketchToJSON(sketch) {
  if (!sketch) return null;
  return sketch.regions ? [...sketch.regions] : {polyline: sketch.polyline};
}

// The case as the CLI reads it. withRecordings=false leaves the recordings out (a world to parse against).
export function toCaseJSON(c, withRecordings = true) {
  const out = {format: "tabula-case/1", name: c.name, ...c.extra, domain: c.domain};
  if (c.map) out.map = c.map;
  out.world = {regions: c.regions.map(regionToJSON)};
  out.recordings = withRecordings
    ? c.recordings.map(r => ({utterance: r.utterance, sketch: sketchToJSON(r.sketch)}))
    : [];
  return out;
}

// "car(groceries, bag(apple)), keys" -> nested objects; the inverse of formatObjects.
export function parseObjects(text) {
  let pos = 0;
  const fail = msg => { throw new Error(`objects: ${msg} (got '${text}')`); };
  function list(depth) {
    const out = [];
    for (;;) {
      const m = /^[^,()]*/.exec(text.slice(pos));
      const name = m[0].trim();
      pos += m[0].length;
      const item = {name, objects: []};
      if (text[pos] === "(") {
        pos += 1;
        item.objects = list(depth + 1);
        if (text[pos] !== ")") fail("a '(' is not closed");
        pos += 1;
        const rest = /^\s*/.exec(text.slice(pos));
        pos += rest[0].length;
      }
      if (item.name) out.push(item); else if (item.objects.length) fail("a '(' needs an object name before it");
      if (text[pos] === ",") { pos += 1; continue; }
      if (text[pos] === ")" && depth > 0) return out;
      if (pos >= text.length) { if (depth > 0) fail("a '(' is not closed"); return out; }
      fail(`unexpected '${text[pos]}'`);
    }
  }
  return list(0);
}

export function formatObjects(objects) {
  return objects.map(o => o.name + (o.objects.length ? `(${formatObjects(o.objects)})` : "")).join(", ");
}

export function uniqueName(c, base) {
  const names = new Set(allNames(c));
  for (let i = 1; ; i++) if (!names.has(`${base} ${i}`)) return `${base} ${i}`;
}

function* objectNames(objects) {
  for (const o of objects) { yield o.name; yield* objectNames(o.objects); }
}

export function allNames(c) {
  return c.regions.flatMap(r => [r.name, ...objectNames(r.objects)]);
}

// The region holding a place (a region's own name, or an object nested anywhere in it).
export function regionOf(c, name, created = []) {
  for (const r of c.regions) {
    if (r.name === name || [...objectNames(r.objects)].includes(name)) return r;
  }
  const made = created.find(([object]) => object === name);
  return made && made[1] !== name ? regionOf(c, made[1]) : null;
}

export function centroid(polygon) {
  let a = 0, x = 0, y = 0;
  for (let i = 0; i < polygon.length; i++) {
    const [x0, y0] = polygon[i], [x1, y1] = polygon[(i + 1) % polygon.length];
    const f = x0 * y1 - x1 * y0;
    a += f; x += (x0 + x1) * f; y += (y0 + y1) * f;
  }
  if (Math.abs(a) < 1e-12) return polygon[0];
  return [x / (3 * a), y / (3 * a)];
}

export function pointInPolygon([px, py], polygon) {
  let inside = false;
  for (let i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
    const [xi, yi] = polygon[i], [xj, yj] = polygon[j];
    if ((yi > py) !== (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

export function sketchSummary(sketch) {
  if (!sketch) return "no sketch yet";
  if (sketch.regions) return sketch.regions.join(" → ");
  return `a line of ${sketch.polyline.length} points`;
}
