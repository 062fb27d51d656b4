// The web viewer's frame time in headless Chromium (SwiftShader WebGL2): the 1M-triangle scene
// of bench_render (bench/render), written by `bench_render --write PREFIX --frames 0`, drawn
// by web/viewer.html from bench_render's camera (eye 0,3,7, target 0,0,0, vertical field of
// view 0.9 rad) along its orbit, geometries interleaved frame by frame.
//
//   node bench/web/frame_time.mjs --prefix PREFIX [--size 1920x1080] [--frames 8] [--warmup 2]
//                                 [--samples 1]
//
// Each frame is timed from the start of drawing to the end of a one-pixel read (the GPU is
// done); bench_render times its draw and the read-back of the whole image. bench/web/run.sh
// runs both.
import path from 'node:path';

import { openViewer, serve } from '../../web/test/browser.mjs';
import { launch } from '../../web/test/browser.mjs';

const a = { size: '1920x1080', frames: '8', warmup: '2', samples: '1' };
const argv = process.argv.slice(2);
for (let i = 0; i + 1 < argv.length; i += 2) a[argv[i].replace(/^--/, '')] = argv[i + 1];
if (!a.prefix)
  throw new Error('--prefix PREFIX is needed (bench_render --write PREFIX --frames 0)');
const frames = Number(a.frames),
  warmup = Number(a.warmup);
const geometries = ['euclidean', 'hyperbolic', 'elliptic'];

const server = await serve({ files: path.dirname(path.resolve(a.prefix)) });
const browser = await launch();
try {
  const [w, h] = a.size.split('x').map(Number);
  const pages = [];
  for (const g of geometries) {
    const query = {
      src: `/files/${path.basename(a.prefix)}${g}.glb`,
      eye: '0,3,7',
      target: '0,0,0',
      fov: String((0.9 * 180) / Math.PI),
      size: a.size,
      samples: a.samples,
    };
    const { page, title, errors } = await openViewer(browser, server.url, query, {
      width: w,
      height: h,
    });
    if (title !== 'curvify: drawn') throw new Error(`${g}: ${title} ${errors.join(' | ')}`);
    const info = await page.evaluate(() => {
      const s = window.curvify.state.space;
      return { triangles: s.draws.reduce((n, d) => n + d.triangles, 0), passes: s.passes.length };
    });
    pages.push({ g, page, ...info, ms: 0 });
  }
  for (let k = 0; k < warmup + frames; ++k)
    for (const p of pages) {
      const ms = await p.page.evaluate((k) => window.curvify.frameTime(k), k);
      if (k >= warmup) p.ms += ms / frames;
    }
  console.log(
    `${a.size}, ${a.samples} sample(s), lit, ${frames} frames after ${warmup} warm-up, headless Chromium`,
  );
  console.log('| geometry | triangles a pass | s/frame | x euclidean |\n|---|---|---|---|');
  for (const p of pages)
    console.log(
      `| ${p.g} | ${p.triangles} | ${(p.ms / 1000).toFixed(3)} | ${(p.ms / pages[0].ms).toFixed(2)} |`,
    );
} finally {
  await browser.close();
  await server.close();
}
