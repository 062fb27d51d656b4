// Shared by the web viewer's browser tests: arguments, the tools, Chromium with WebGL2, checks.
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { exposureOf, meterSize } from '../../web/src/look.js';
import { launch } from '../../web/test/browser.mjs';

export const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

// --name value pairs.
export function args() {
  const out = {};
  const argv = process.argv.slice(2);
  for (let i = 0; i + 1 < argv.length; i += 2) out[argv[i].replace(/^--/, '')] = argv[i + 1];
  return out;
}

export function skip(reason) {
  console.log(`skipped: ${reason}`);
  process.exit(77);
}

// Chromium, or a skip when it has no WebGL2 (SwiftShader) to give.
export async function browserWithWebGL() {
  let browser;
  try {
    browser = await launch();
  } catch (e) {
    skip(`Chromium does not start: ${String(e.message).split('\n')[0]}`);
  }
  const page = await browser.newPage();
  const webgl = await page.evaluate(() => {
    const gl = document.createElement('canvas').getContext('webgl2');
    return gl ? gl.getParameter(gl.VERSION) : null;
  });
  await page.close();
  if (!webgl) {
    await browser.close();
    skip('Chromium has no WebGL2 here (SwiftShader missing?)');
  }
  return browser;
}

export function convert(curvify, input, output, geometry) {
  execFileSync(curvify, ['-q', input, '-o', output, '--geometry', geometry], {
    stdio: 'inherit',
  });
}

// curvify-view's image of `file` with `flags` (an object of curvify-view options); skips when
// it has no OpenGL (exit code 3).
export function renderReference(view, file, output, flags) {
  const argv = [file, '-q', '-o', output];
  for (const [k, v] of Object.entries(flags)) argv.push(`--${k}`, String(v));
  const r = spawnSync(view, argv, { encoding: 'utf8' });
  if (r.status === 3) skip(`curvify-view has no OpenGL: ${r.stderr.trim()}`);
  if (r.status !== 0)
    throw new Error(`curvify-view ${argv.join(' ')}: exit ${r.status}: ${r.stderr.trim()}`);
}

export function mkdirs(...dirs) {
  for (const d of dirs) fs.mkdirSync(d, { recursive: true });
}

// Collects failed checks; finish() prints them and exits non-zero when there are any.
export class Checks {
  constructor() {
    this.failed = [];
    this.count = 0;
  }
  expect(ok, message) {
    ++this.count;
    if (!ok) {
      this.failed.push(message);
      console.log(`FAIL: ${message}`);
    }
    return ok;
  }
  finish() {
    console.log(`${this.count - this.failed.length} of ${this.count} checks passed`);
    process.exit(this.failed.length ? 1 : 0);
  }
}

// curvify-view's auto exposure for `flags` (docs/viewer.md): its meter pass, rendered by the CLI
// as an EXR (linear, exposure 1, one sample, transparent background, the meter's size), read
// with oiiotool, and the percentile rule. null without oiiotool (openimageio-tools).
export function viewAutoExposure(view, file, output, flags) {
  const [width, height] = String(flags.size).split('x').map(Number);
  const [w, h] = meterSize(width, height);
  const meter = { ...flags, size: `${w}x${h}`, samples: 1, background: '0,0,0,0' };
  delete meter.fog;
  delete meter.exposure;
  renderReference(view, file, output, meter);
  const dump = spawnSync('oiiotool', ['--dumpdata', output], {
    encoding: 'utf8',
    maxBuffer: 1 << 26,
  });
  if (dump.error || dump.status !== 0) return null;
  const rgba = [];
  for (const line of dump.stdout.split('\n')) {
    const m = /Pixel \(\d+, \d+\):\s+(.*)$/.exec(line);
    if (m) rgba.push(...m[1].trim().split(/\s+/).slice(0, 4).map(Number));
  }
  return rgba.length === w * h * 4 ? exposureOf(rgba) : null;
}

// The web viewer's auto exposure `web` within `tolerance` (relative) of curvify-view's `view`
// (viewAutoExposure's; null: not measured, nothing to check).
export function expectSameExposure(checks, id, web, view, tolerance) {
  if (view === null) return;
  checks.expect(
    Math.abs(web / view - 1) <= tolerance,
    `${id}: auto exposure ${web.toFixed(4)} against curvify-view's ${view.toFixed(4)}`,
  );
}
