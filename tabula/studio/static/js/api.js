// Talking to the studio's JSON API: every error comes back as the CLI's one-line message.

export class ApiError extends Error {
  constructor(message, status) { super(message); this.status = status; }
}

let pending = 0;
function busy(delta) {
  pending += delta;
  document.body.dataset.busy = String(pending);
}

// call("POST", "/api/synthesize", body, {backend: "astar"}) -> parsed JSON, text or a Blob (as: "blob").
export async function call(method, path, body, query, as) {
  const url = path + (query && Object.keys(query).length ? "?" + new URLSearchParams(query) : "");
  const init = {method, headers: {}};
  if (body !== undefined) {
    init.body = typeof body === "string" ? body : JSON.stringify(body);
    init.headers["Content-Type"] = "application/json";
  }
  busy(+1);
  try {
    const response = await fetch(url, init);
    const type = response.headers.get("content-type") || "";
    if (!response.ok) {
      let message = `HTTP ${response.status}`;
      if (type.includes("json")) message = (await response.json()).error || message;
      throw new ApiError(message, response.status);
    }
    if (as === "blob") return await response.blob();
    if (type.includes("json")) return await response.json();
    return await response.text();
  } finally {
    busy(-1);
  }
}

export const get = (path, query) => call("GET", path, undefined, query);
export const post = (path, body, query, as) => call("POST", path, body, query, as);
