// Headless Chromium for the web viewer's tests, benchmark and screenshots: a static server for
// web/ (and the files to open) on 127.0.0.1, and Chromium driven by puppeteer-core with
// SwiftShader WebGL2 (no GPU needed; the system's /usr/bin/chromium, Debian's `chromium`).
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import puppeteer from 'puppeteer-core';

const here = path.dirname(fileURLToPath(import.meta.url));
export const webRoot = path.resolve(here, '..');

const TYPES = {
  '.html': 'text/html',
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.json': 'application/json',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.wasm': 'application/wasm',
};

// Serves web/ at /, `modules` (a node_modules folder) at /node_modules/ and `files` (a folder)
// at /files/. Resolves to { url, close() }.
export function serve({ modules = path.join(webRoot, 'node_modules'), files }) {
  const roots = [
    ['/node_modules/', modules],
    ['/files/', files],
    ['/', webRoot],
  ];
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    for (const [prefix, dir] of roots) {
      if (!dir || !url.startsWith(prefix)) continue;
      const file = path.resolve(dir, '.' + url.slice(prefix.length - 1));
      if (!file.startsWith(path.resolve(dir))) break;
      fs.readFile(file, (error, data) => {
        if (error) {
          res.writeHead(404);
          res.end('not found');
        } else {
          res.writeHead(200, {
            'content-type': TYPES[path.extname(file)] || 'application/octet-stream',
          });
          res.end(data);
        }
      });
      return;
    }
    res.writeHead(404);
    res.end('not found');
  });
  return new Promise((resolve) =>
    server.listen(0, '127.0.0.1', () =>
      resolve({
        url: `http://127.0.0.1:${server.address().port}`,
        close: () => new Promise((r) => server.close(r)),
      }),
    ),
  );
}

export const CHROMIUM = process.env.CURVIFY_CHROMIUM || '/usr/bin/chromium';

// The flags that give headless WebGL2 through SwiftShader on a machine without network or GPU.
export const CHROMIUM_FLAGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--use-gl=angle',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--force-color-profile=srgb',
  '--hide-scrollbars',
];

export function launch() {
  return puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: CHROMIUM_FLAGS,
    protocolTimeout: 600000,
  });
}

// Opens the viewer with `query` (an object of query parameters), waits (unless wait is false)
// for its title to say drawn or error, and returns { title, errors (console errors and page
// errors), page }.
export async function openViewer(
  browser,
  base,
  query,
  { timeout = 300000, width, height, wait = true } = {},
) {
  const page = await browser.newPage();
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  if (width && height) await page.setViewport({ width, height, deviceScaleFactor: 1 });
  const search = new URLSearchParams(query).toString();
  await page.goto(`${base}/viewer.html?${search}`);
  if (wait)
    await page.waitForFunction(() => /^curvify: (drawn|error)/.test(document.title), {
      timeout,
      polling: 100,
    });
  return { title: await page.title(), errors, page };
}

// The viewer's current frame as { width, height, data: Uint8Array RGBA, top row first }.
export async function pixels(page) {
  const p = await page.evaluate(() => window.curvify.pixels());
  return { width: p.width, height: p.height, data: new Uint8Array(Buffer.from(p.rgba, 'base64')) };
}
