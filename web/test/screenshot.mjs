// A screenshot of the web viewer page (canvas and overlay) in headless Chromium, as in README.md:
//   node web/test/screenshot.mjs FILE.glb OUT.png [WIDTHxHEIGHT] [QUERY]
// QUERY: more viewer parameters, e.g. 'eye=-11,1.8,2.5&target=0,1.4,0&fov=70'.
import path from 'node:path';

import { launch, openViewer, serve } from './browser.mjs';

const [file, out, size = '960x540', query = ''] = process.argv.slice(2);
if (!file || !out) {
  console.error('usage: node web/test/screenshot.mjs FILE.glb OUT.png [WIDTHxHEIGHT] [QUERY]');
  process.exit(1);
}
const [width, height] = size.split('x').map(Number);
const server = await serve({ files: path.dirname(path.resolve(file)) });
const browser = await launch();
try {
  const params = {
    src: `/files/${path.basename(file)}`,
    ...Object.fromEntries(new URLSearchParams(query)),
  };
  const { page, title, errors } = await openViewer(browser, server.url, params, { width, height });
  if (title !== 'curvify: drawn') throw new Error(`${title} ${errors.join(' | ')}`);
  await page.screenshot({ path: out });
  console.log(out);
} finally {
  await browser.close();
  await server.close();
}
