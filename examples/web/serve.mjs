// serve.mjs: a static file server for the viewer, node's own http module, no network beyond the loopback.
//   /               examples/web (the page, its modules, node_modules/three)
//   /generated/     the repository's generated/ (the tables and nk_lut.glsl exactly as nkc wrote them)
//   /env/studio.exr the nkenv studio, written on first use with <build>/nkenv when --build is given
// Usage: node examples/web/serve.mjs [--build DIR] [--port N] [--host H]
// Importable: startServer({root, generated, env, port}) resolves to {server, url}.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import {execFileSync} from 'node:child_process';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..', '..');

const types = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.json': 'application/json', '.glsl': 'text/plain; charset=utf-8', '.css': 'text/css', '.png': 'image/png',
  '.exr': 'application/octet-stream', '.ktx2': 'image/ktx2', '.wasm': 'application/wasm', '.gltf': 'model/gltf+json',
};

// Maps a URL path to a file under one of the served roots, refusing anything that climbs out of it.
function resolveFile(urlPath, roots) {
  const clean = decodeURIComponent(urlPath.split('?')[0]);
  for (const [prefix, dir] of roots) {
    if (!clean.startsWith(prefix)) continue;
    const file = path.resolve(dir, '.' + clean.slice(prefix.length - 1));
    if (file !== dir && !file.startsWith(dir + path.sep)) return null;
    return file;
  }
  return null;
}

export function startServer({generated = path.join(repo, 'generated'), env = null, port = 0, host = '127.0.0.1'} = {}) {
  const roots = [['/generated/', path.resolve(generated)], ['/', here]];
  if (env) roots.unshift(['/env/', path.resolve(env)]);
  const server = http.createServer((req, res) => {
    let file = resolveFile(req.url, roots);
    if (file && fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    if (!file || !fs.existsSync(file)) {
      res.writeHead(404, {'content-type': 'text/plain'});
      res.end(`not found: ${req.url}\n`);
      return;
    }
    const body = fs.readFileSync(file);
    res.writeHead(200, {'content-type': types[path.extname(file)] || 'application/octet-stream',
                        'content-length': body.length, 'cache-control': 'no-store'});
    res.end(body);
  });
  return new Promise((ok) => server.listen(port, host, () => ok({server, url: `http://${host}:${server.address().port}/`})));
}

// Writes <build>/web/studio.exr with nkenv unless it is there, and returns its folder.
export function studioDir(build) {
  const dir = path.join(path.resolve(build), 'web');
  const exr = path.join(dir, 'studio.exr');
  if (!fs.existsSync(exr)) {
    fs.mkdirSync(dir, {recursive: true});
    execFileSync(path.join(path.resolve(build), 'nkenv'), ['studio', '-o', exr], {stdio: 'inherit'});
  }
  return dir;
}

function parseArgs(argv) {
  const opts = {build: null, port: 8080, host: '127.0.0.1'};
  for (let i = 0; i < argv.length; ++i) {
    const value = argv[i + 1];
    if (argv[i] === '--build' && value) opts.build = argv[++i];
    else if (argv[i] === '--port' && value) opts.port = Number(argv[++i]);
    else if (argv[i] === '--host' && value) opts.host = argv[++i];
    else throw new Error(`serve.mjs: unknown or incomplete option '${argv[i]}' (expected --build DIR, --port N, --host H)`);
  }
  return opts;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  try {
    const opts = parseArgs(process.argv.slice(2));
    const env = opts.build ? studioDir(opts.build) : null;
    const {url} = await startServer({env, port: opts.port, host: opts.host});
    console.log(`nkc material viewer: ${url}${env ? '' : '  (no --build: only env=uniform works)'}`);
  } catch (e) {
    console.error(e.message);
    process.exit(1);
  }
}
