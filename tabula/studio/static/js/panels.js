// The side panels: regions, recordings, the parse, the program, verification and simulation.
// Parses and programs are drawn from the API's JSON generically, so keys the library adds show up.

import {formatObjects, sketchSummary} from "./model.js";
import {regionColour, SKETCH_COLOURS} from "./canvas.js";

// h("li", {class: "x", onclick: f}, child, "text") -> an element.
export function h(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith("on")) node.addEventListener(k.slice(2), v);
    else if (k === "dataset") Object.assign(node.dataset, v);
    else if (k === "value") node.value = v;
    else if (k === "checked") node.checked = !!v;
    else node.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined && c !== false) node.append(c);
  return node;
}

// ---------------------------------------------------------------- regions

export function renderRegions(app) {
  const list = document.getElementById("regions");
  const c = app.case;
  if (!c.regions.length) {
    list.replaceChildren(h("li", {class: "help"}, "No regions yet: pick Rectangle or Polygon and draw on the map."));
    return;
  }
  list.replaceChildren(...c.regions.map((r, i) => {
    const swatch = h("span", {class: "swatch"});
    swatch.style.background = regionColour(i);
    return h("li", {class: "region-item" + (app.selectedRegion === i ? " selected" : ""), dataset: {index: i},
                    onclick: e => { if (e.target.tagName !== "INPUT" && e.target.tagName !== "BUTTON") app.selectRegion(i); }},
      h("div", {class: "line"}, swatch,
        h("input", {class: "region-name", value: r.name, "aria-label": "region name", onfocus: () => app.selectRegion(i, false),
                    onchange: e => app.renameRegion(i, e.target.value)}),
        h("label", {title: "a no-go zone: no sketch may enter it"},
          h("input", {type: "checkbox", class: "region-avoid", checked: r.avoid, onchange: e => app.setAvoid(i, e.target.checked)}), " avoid"),
        h("button", {type: "button", class: "region-delete", title: "delete the region", onclick: () => app.deleteRegion(i)}, "✕")),
      h("input", {class: "region-objects", value: formatObjects(r.objects), placeholder: "objects, e.g. car(groceries)",
                  "aria-label": "objects", onchange: e => app.setObjects(i, e.target.value)}),
      r.polygon ? null : h("div", {class: "help"}, "no outline (a polyline never enters it)"));
  }));
}

// ---------------------------------------------------------------- recordings

export function renderRecordings(app) {
  const list = document.getElementById("recordings");
  const c = app.case;
  const speech = window.SpeechRecognition || window.webkitSpeechRecognition;
  list.replaceChildren(...c.recordings.map((rec, i) => {
    const dot = h("span", {class: "swatch"});
    dot.style.background = SKETCH_COLOURS[i % SKETCH_COLOURS.length];
    return h("li", {class: "recording-item" + (app.selectedRecording === i ? " selected" : ""), dataset: {index: i},
                    onclick: () => app.selectRecording(i)},
      h("div", {class: "line"}, dot, h("span", {class: "index"}, `Recording ${i + 1}`), h("span", {class: "spacer"}),
        speech ? h("button", {type: "button", class: "mic", title: "speak the utterance", onclick: () => app.listen(i)}, "🎤") : null,
        h("button", {type: "button", class: "rec-up", title: "move up", disabled: i === 0, onclick: () => app.moveRecording(i, -1)}, "↑"),
        h("button", {type: "button", class: "rec-down", title: "move down", disabled: i === c.recordings.length - 1,
                     onclick: () => app.moveRecording(i, 1)}, "↓"),
        h("button", {type: "button", class: "rec-remove", title: "remove the recording", onclick: () => app.removeRecording(i)}, "✕")),
      h("textarea", {class: "utterance", rows: 2, placeholder: "what the person says, e.g. When I arrive, bring in the groceries.",
                     value: rec.utterance, oninput: e => app.setUtterance(i, e.target.value, false),
                     onchange: e => app.setUtterance(i, e.target.value, true)}),
      h("div", {class: "line"}, h("span", {class: "sketch-summary"}, "sketch: " + sketchSummary(rec.sketch)),
        h("button", {type: "button", class: "rec-draw", onclick: () => { app.selectRecording(i); app.setTool("sketch"); }}, "draw"),
        h("button", {type: "button", class: "rec-clear", disabled: !rec.sketch, onclick: () => app.setSketch(null, i)}, "clear")));
  }));
}

// ---------------------------------------------------------------- the parse

function callText(call) {
  if (!call || typeof call !== "object") return [String(call)];
  const args = Object.entries(call.args || {});
  const out = [call.action, "("];
  args.forEach(([name, value], j) => {
    if (j) out.push(", ");
    out.push(value === null ? h("span", {class: "hole", title: "a hole: synthesis fills it"}, `?${name}`) : `${name}=${value}`);
  });
  out.push(")");
  return out;
}

function valueNodes(key, value) {
  if (key === "commands") {
    return value.map((c, j) => h("div", {}, j ? "then " : "",
      ...(c.alternatives || []).flatMap((a, k) => [k ? " or " : "", ...callText(a)])));
  }
  if (key === "trigger") return callText(value);
  if (Array.isArray(value)) {
    return value.map(v => h("div", {}, typeof v === "object" && v !== null
      ? Object.entries(v).map(([k, x]) => `${k}: ${Array.isArray(x) ? x.join(", ") : JSON.stringify(x)}`).join("; ")
      : String(v)));
  }
  return [typeof value === "object" ? JSON.stringify(value) : String(value)];
}

export function renderParse(el, hints) {
  if (!hints) { el.replaceChildren(h("p", {class: "help"}, "Type an utterance to see its parse.")); return; }
  const clauses = hints.clauses || [];
  const nodes = clauses.map(c => {
    const rows = Object.entries(c).filter(([k, v]) => k !== "text" && k !== "kind" && !(Array.isArray(v) && !v.length));
    return h("div", {class: `clause ${c.kind}`},
      h("div", {}, h("b", {}, `${c.kind} clause`), `: “${c.text}”`),
      rows.length ? h("dl", {}, ...rows.flatMap(([k, v]) => [h("dt", {}, k), h("dd", {}, ...valueNodes(k, v))])) : null);
  });
  const others = Object.entries(hints).filter(([k]) => k !== "clauses");
  if (others.length) nodes.push(h("dl", {}, ...others.flatMap(([k, v]) => [h("dt", {}, k), h("dd", {}, ...valueNodes(k, v))])));
  el.replaceChildren(...(nodes.length ? nodes : [h("p", {class: "help"}, "(no clauses)")]));
}

// ---------------------------------------------------------------- the program

function marks(actions) {
  const out = [];
  for (const a of actions) {
    for (const [k, v] of Object.entries(a)) {
      if (k === "action" || k === "args") continue;
      for (const m of Array.isArray(v) ? v : [v]) out.push(h("span", {class: `mark ${m}`, title: `${a.action}: ${k}`}, String(m)));
    }
  }
  return out;
}

export function renderProgram(app, answer) {
  const el = document.getElementById("program");
  const warnings = document.getElementById("warnings");
  warnings.replaceChildren(...(answer ? answer.warnings : []).map(w => h("li", {class: `warning ${w.kind}`}, w.message)));
  if (!answer) { el.replaceChildren(); return; }
  if (answer.failed) {
    el.replaceChildren(h("p", {class: "failed"}, answer.failed.message));
    return;
  }
  el.replaceChildren(...answer.steps.map(part => h("div", {class: "part", dataset: {recording: part.recording}},
    h("div", {class: "head"}, part.head),
    ...part.entry.map(line => h("div", {class: "entry"}, line)),
    h("ol", {class: "steps"}, ...part.steps.map(step => h("li", {class: "step", dataset: {number: step.number, state: step.state}},
      `${step.number}. ${step.text}`, ...marks(step.actions)))),
    ...part.ending.map(line => h("div", {class: "ending"}, line)))),
    ...(answer.keeps || []).map(line => h("div", {class: "keeps"}, line)));
}

// ---------------------------------------------------------------- verification

export function renderVerify(app, report) {
  const el = document.getElementById("verify-result");
  if (!report) { el.replaceChildren(); return; }
  if (report.failed) { el.replaceChildren(h("p", {class: "failed"}, report.failed)); return; }
  const items = report.properties.map((p, i) => h("li", {},
    h("span", {class: "verdict " + (p.holds ? "ok" : "bad")}, p.holds ? "holds" : "FAILS"), " ", h("code", {}, p.property),
    p.counterexample ? h("div", {class: "row"},
      h("button", {type: "button", class: "cx-show", onclick: () => app.showTrace(p.counterexample.steps.map(s => s.location))}, "show on the map"),
      h("button", {type: "button", class: "cx-simulate", onclick: () => app.simulateScript(p.counterexample.events, p.counterexample.simulate_steps)}, "simulate it"),
      h("span", {class: "cx-events"}, "events: " + (p.counterexample.events.join(", ") || "(none)"))) : null));
  el.replaceChildren(
    h("p", {}, h("span", {class: "verdict " + (report.ok ? "ok" : "bad")}, report.ok ? "verdict: ok" : "verdict: FAILS"),
      ` — ${report.states} states, ${report.transitions} transitions, ${report.configurations} robot configurations`),
    items.length ? h("ul", {class: "properties"}, ...items) : null,
    h("pre", {class: "report"}, report.text));
}

// ---------------------------------------------------------------- simulation

export function renderSimulation(app, run) {
  const events = document.getElementById("sim-events");
  const el = document.getElementById("sim-result");
  if (!run) { events.replaceChildren(); el.replaceChildren(h("p", {class: "help"}, "Synthesize, then step through a run.")); return; }
  const button = token => h("button", {type: "button", class: "sim-event" + (run.choices.includes(token) ? " awaited" : ""),
                                       dataset: {token}, onclick: () => app.simulateEvent(token)}, token === "-" ? "nothing happens" : token);
  events.replaceChildren(h("span", {class: "help"}, "events:"), ...run.events.map(button), button("-"));
  const shown = v => (v === "" ? '""' : String(v));
  const rows = run.steps.map((s, i) => {
    const before = i ? run.steps[i - 1].robot : {};
    const changes = Object.entries(s.robot).filter(([k, v]) => !i || before[k] !== v).map(([k, v]) => `${k}=${shown(v)}`);
    const all = Object.entries(s.robot).map(([k, v]) => `${k}=${shown(v)}`).join(" ");
    return h("tr", {class: s.failed_preconditions.length ? "failed" : "", title: all},
      h("td", {}, String(s.step)), h("td", {}, s.action), h("td", {}, s.event || ""), h("td", {}, s.location),
      h("td", {}, i ? changes.join(" ") : "start: " + changes.join(" "),
        ...s.failed_preconditions.map(f => h("div", {class: "failed"}, "precondition fails: " + f))));
  });
  el.replaceChildren(
    h("table", {}, h("tr", {}, ...["step", "action", "event", "at", "robot state changes"].map(t => h("th", {}, t))), ...rows),
    h("p", {class: "sim-end"}, "end: " + run.message),
    run.script.length ? h("p", {class: "help"}, "script: " + run.script.join(", ")) : null);
}
