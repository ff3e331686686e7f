// A dependency-free static server for dist/ on 127.0.0.1. Prints its URL on the first line.
// Usage: node serve.mjs [PORT]   (PORT also from $PORT; 0 picks a free port; default 8080)
import { createReadStream } from "node:fs";
import { stat } from "node:fs/promises";
import { createServer } from "node:http";
import path from "node:path";
import { fileURLToPath } from "node:url";

const root = path.join(path.dirname(fileURLToPath(import.meta.url)), "dist");
const port = Number(process.argv[2] ?? process.env.PORT ?? 8080);
const TYPES = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".wasm": "application/wasm",
  ".json": "application/json",
  ".png": "image/png",
  ".svg": "image/svg+xml",
};

const server = createServer(async (req, res) => {
  let pathname;
  try {
    pathname = decodeURIComponent(new URL(req.url ?? "/", "http://localhost").pathname);
  } catch {
    res.writeHead(400, { "content-type": "text/plain" }).end("bad request\n");
    return;
  }
  // A rooted path normalizes with no ".." left, so the file is always inside dist/.
  const file = path.join(root, path.normalize(pathname));
  const target = file.endsWith(path.sep) ? path.join(file, "index.html") : file;
  const info = await stat(target).catch(() => null);
  if (!info?.isFile() || (req.method !== "GET" && req.method !== "HEAD")) {
    res.writeHead(info ? 405 : 404, { "content-type": "text/plain" }).end(info ? "method not allowed\n" : "not found\n");
    return;
  }
  res.writeHead(200, {
    "content-type": TYPES[path.extname(target)] ?? "application/octet-stream",
    "content-length": info.size,
    "cache-control": "no-cache",
  });
  if (req.method === "HEAD") res.end();
  else createReadStream(target).pipe(res);
});
server.listen(port, "127.0.0.1", () => console.log(`pnpkit web: http://127.0.0.1:${server.address().port}/`));
