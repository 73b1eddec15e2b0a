// A static server for the Foxglove Studio 1.48 page (index.html, main.js): `/` and `/app/*`
// from this folder, `/node_modules/*` from the installed packages, `/layout.json` from
// bags/foxglove_layout.json and `/bags/*` from bags/ (with HTTP range requests, which Studio's
// remote-file source reads an .mcap file by). Listens on 127.0.0.1 only and prints
// `{"port": N}` once it does.
//
//   node tests/foxglove/studio/serve.mjs NODE_MODULES [PORT]     (PORT 0: a free one)
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
import { dirname, extname, join, normalize, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const root = resolve(here, "../../..");
const [modules, port = "0"] = process.argv.slice(2);
if (!modules) {
  console.error("usage: serve.mjs NODE_MODULES [PORT]");
  process.exit(2);
}
const types = {
  ".html": "text/html",
  ".js": "text/javascript",
  ".json": "application/json",
  ".wasm": "application/wasm",
  ".css": "text/css",
  ".png": "image/png",
  ".svg": "image/svg+xml",
  ".woff2": "font/woff2",
  ".ttf": "font/ttf",
};

/** The file a URL path names, or null (nothing outside the three places is served). */
function fileOf(path) {
  const clean = normalize(decodeURIComponent(path));
  if (clean.includes("..")) return null;
  if (clean === "/" || clean === "/index.html") return join(here, "index.html");
  if (clean === "/layout.json") return join(root, "bags/foxglove_layout.json");
  if (clean.startsWith("/app/")) return join(here, clean.slice(5));
  if (clean.startsWith("/bags/")) return join(root, "bags", clean.slice(6));
  if (clean.startsWith("/node_modules/")) return join(modules, clean.slice(14));
  return null;
}

const server = createServer(async (req, res) => {
  const path = new URL(req.url, "http://127.0.0.1").pathname;
  if (path === "/favicon.ico") {
    res.writeHead(204);
    res.end();
    return;
  }
  const file = fileOf(path);
  try {
    if (!file) throw new Error("not served");
    const body = await readFile(file);
    const type = types[extname(file)] ?? "application/octet-stream";
    const range = /^bytes=(\d*)-(\d*)$/.exec(req.headers.range ?? "");
    if (range) {
      const start = range[1] === "" ? body.length - Number(range[2]) : Number(range[1]);
      const end = range[1] === "" || range[2] === "" ? body.length - 1 : Number(range[2]);
      res.writeHead(206, {
        "content-type": type,
        "accept-ranges": "bytes",
        "content-range": `bytes ${start}-${end}/${body.length}`,
        "content-length": end - start + 1,
      });
      res.end(body.subarray(start, end + 1));
      return;
    }
    res.writeHead(200, { "content-type": type, "accept-ranges": "bytes", "content-length": body.length });
    res.end(req.method === "HEAD" ? undefined : body);
  } catch {
    res.writeHead(404);
    res.end();
  }
});
server.listen(Number(port), "127.0.0.1", () => {
  console.log(JSON.stringify({ port: server.address().port }));
});
