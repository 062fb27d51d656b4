// The web viewer loads `curvify --meshopt` output (EXT_meshopt_compression, three.js's
// MeshoptDecoder): every bundled sample in hyperbolic space, plain and --meshopt, drawn in
// headless Chromium without console errors, to the same pixels (the codec is lossless, so
// three.js must get the same floats and indices).
//
//   node tests/web/meshopt.mjs --curvify PATH --work DIR
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import { openViewer, pixels, serve } from '../../web/test/browser.mjs';
import { writePng } from '../../web/test/images.mjs';
import { args, browserWithWebGL, Checks, mkdirs, repo } from './common.mjs';

const a = args();
const work = path.resolve(a.work);
const files = path.join(work, 'files');
mkdirs(files);
const checks = new Checks();

function extensionsRequired(file) {
  const b = fs.readFileSync(file);
  const json = JSON.parse(b.subarray(20, 20 + b.readUInt32LE(12)).toString('utf8'));
  return json.extensionsRequired || [];
}

const browser = await browserWithWebGL();
const server = await serve({ files });
try {
  for (const sample of ['lattice', 'lego', 'museum', 'space']) {
    const images = {};
    for (const kind of ['plain', 'meshopt']) {
      const name = `${sample}-${kind}.glb`;
      const file = path.join(files, name);
      const flags = kind === 'meshopt' ? ['--meshopt'] : [];
      execFileSync(
        a.curvify,
        ['-q', path.join(repo, 'samples', `${sample}.glb`), '-o', file, ...flags],
        { stdio: 'inherit' },
      );
      if (kind === 'meshopt')
        checks.expect(
          extensionsRequired(file).includes('EXT_meshopt_compression'),
          `${sample}: --meshopt output does not require EXT_meshopt_compression`,
        );
      const { title, errors, page } = await openViewer(browser, server.url, {
        src: `/files/${name}`,
        size: '160x120',
      });
      checks.expect(title === 'curvify: drawn', `${sample} ${kind}: the page says '${title}'`);
      checks.expect(
        errors.length === 0,
        `${sample} ${kind}: console errors: ${errors.join(' | ')}`,
      );
      if (title === 'curvify: drawn') images[kind] = await pixels(page);
      await page.close();
    }
    if (!images.plain || !images.meshopt) continue;
    writePng(path.join(work, `${sample}-meshopt.png`), images.meshopt);
    let differing = 0;
    for (let i = 0; i < images.plain.data.length; ++i)
      if (images.plain.data[i] !== images.meshopt.data[i]) ++differing;
    const d = images.plain.data;
    let drawn = 0; // pixels unlike the top-left one (the background); space draws ~40 of them
    for (let i = 0; i < d.length; i += 4)
      if (d[i] !== d[0] || d[i + 1] !== d[1] || d[i + 2] !== d[2]) ++drawn;
    checks.expect(drawn >= 16, `${sample}: the plain image is (nearly) empty`);
    checks.expect(
      differing === 0,
      `${sample}: ${differing} bytes differ between plain and --meshopt`,
    );
  }
} finally {
  await browser.close();
  await server.close();
}
checks.finish();
