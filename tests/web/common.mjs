// Shared by the web viewer's browser tests: arguments, the tools, Chromium with WebGL2, checks.
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { exposureOf, meterSize } from '../../web/src/look.js';
import { launch, openViewer, pixels } from '../../web/test/browser.mjs';
import { compare, readPng, srgb8, writePng } from '../../web/test/images.mjs';

export { Checks } from './checks.mjs';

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

// Rewrites a .glb with its JSON edited by `edit(json)` (the binary chunk kept).
export function editGlb(from, to, edit) {
  const b = fs.readFileSync(from);
  const length = b.readUInt32LE(12);
  const json = JSON.parse(b.subarray(20, 20 + length).toString('utf8'));
  edit(json);
  let text = Buffer.from(JSON.stringify(json));
  text = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const rest = b.subarray(20 + length);
  const header = Buffer.alloc(20);
  header.write('glTF', 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(20 + text.length + rest.length, 8);
  header.writeUInt32LE(text.length, 12);
  header.writeUInt32LE(0x4e4f534a, 16);
  fs.writeFileSync(to, Buffer.concat([header, text, rest]));
}

// The agreement every comparison with curvify-view asks for (docs/web.md, "Tests").
export const MIN_IOU = 0.97;
export const MAX_MEAN = 2;
export const BACKGROUND = srgb8([0.05, 0.05, 0.06]); // curvify-view's default, as both write it

// Whether two images agree as the comparisons ask (silhouette IoU and mean colour difference).
export const agrees = (m) => m.iou >= MIN_IOU && m.mean <= MAX_MEAN;

// One view of `file` (served as `src`) in the web viewer against curvify-view's image with the
// same flags (curvify-view's options, also the viewer's query parameters): the page must draw
// without console errors; lit views are compared at the web viewer's auto exposure (passed to
// curvify-view as --exposure; with a fixed `exposure` flag, at that one) and the two auto
// exposures must agree within `exposureTolerance` (relative); the images must agree (MIN_IOU,
// MAX_MEAN). Writes ID-web.png, ID-curvify-view.png and ID-diff.png into `work`.
// ctx: { browser, server, checks, view (curvify-view's path), work }. `inspect(page)` may read
// the page before it closes. Returns { ...compare's figures, web, ref, exposure, viewExposure,
// extra: inspect's result }, or null when the page did not draw.
export async function compareWithView(ctx, { id, src, file, flags, exposureTolerance, inspect }) {
  const { browser, server, checks, work } = ctx;
  const refFile = path.join(work, `${id}-curvify-view.png`);
  const { title, errors, page } = await openViewer(browser, server.url, { src, ...flags });
  checks.expect(title === 'curvify: drawn', `${id}: the page says '${title}'`);
  checks.expect(errors.length === 0, `${id}: console errors: ${errors.join(' | ')}`);
  if (title !== 'curvify: drawn') {
    await page.close();
    return null;
  }
  const lit = !flags.shading || flags.shading === 'lit';
  const exposure = lit ? await page.evaluate(() => window.curvify.exposure()) : undefined;
  renderReference(ctx.view, file, refFile, lit ? { ...flags, exposure } : flags);
  let viewExposure = null;
  if (lit) {
    // The images are compared at the web viewer's exposure; curvify-view's own auto exposure
    // is checked against the web viewer's apart (both meter 64 pixels, where one pixel's
    // specular highlight moves the percentile by a few per cent). With a fixed exposure, the
    // auto exposure is that of the page without it.
    let measured = exposure;
    if (flags.exposure !== undefined) {
      const auto = await openViewer(browser, server.url, { src, ...flags, exposure: 'auto' });
      measured = await auto.page.evaluate(() => window.curvify.exposure());
      await auto.page.close();
    }
    viewExposure = viewAutoExposure(ctx.view, file, path.join(work, `${id}-meter.exr`), flags);
    expectSameExposure(checks, id, measured, viewExposure, exposureTolerance);
  }
  const web = await pixels(page);
  const extra = inspect ? await inspect(page) : undefined;
  await page.close();
  writePng(path.join(work, `${id}-web.png`), web);
  const ref = readPng(refFile);
  const background = flags.background
    ? srgb8(String(flags.background).split(',').map(Number))
    : BACKGROUND;
  const diff = {};
  const m = compare(web, ref, background, diff);
  writePng(path.join(work, `${id}-diff.png`), diff);
  checks.expect(m.iou >= MIN_IOU, `${id}: silhouette IoU ${m.iou.toFixed(4)} < ${MIN_IOU}`);
  checks.expect(
    m.mean <= MAX_MEAN,
    `${id}: mean colour difference ${m.mean.toFixed(2)} > ${MAX_MEAN}`,
  );
  return { ...m, web, ref, background, exposure, viewExposure, extra };
}
