// One bundled sample (samples/, docs/samples.md) in every curved geometry: converted by curvify,
// drawn by the web viewer in headless Chromium and by curvify-view with the same file and
// camera. The page must load without console errors and its image must agree with
// curvify-view's:
//   silhouette IoU >= 0.97 (the silhouette: pixels more than 6 of 255 away from the background
//     in some 8-bit sRGB channel), and
//   mean colour difference <= 2 of 255 (the mean absolute difference of the 8-bit sRGB
//     channels over the union of the two silhouettes).
// Images are compared at the web viewer's auto exposure (given to curvify-view as --exposure);
// the two auto exposures must agree within 10% (curvify-view's from its meter pass, written as
// an EXR and read with oiiotool). In elliptic space the view backwards (eye fixed, target
// mirrored through it) shows the antipodal image: it must agree the same way and cover at least
// 0.5% of the image.
//
//   node tests/web/samples.mjs --sample NAME --curvify PATH --view PATH --work DIR
import path from 'node:path';

import { serve } from '../../web/test/browser.mjs';
import { compare } from '../../web/test/images.mjs';
import {
  args,
  BACKGROUND,
  browserWithWebGL,
  Checks,
  compareWithView,
  convert,
  mkdirs,
  repo,
} from './common.mjs';

// The gallery's cameras (scripts/gallery.sh), source coordinates.
const CAMERAS = {
  lattice: { eye: [3, 2.2, 5], target: [0, 0, 0], fov: 45 },
  lego: { eye: [0, 16, 30], target: [0, 0, 0], fov: 55 },
  museum: { eye: [-11, 1.8, 2.5], target: [0, 1.4, 0], fov: 70 },
  space: { eye: [0, 3, 24], target: [0, 0, 0], fov: 50 },
};
const GEOMETRIES = ['elliptic', 'spherical', 'hyperbolic'];
const SIZE = '400x300';
const MAX_EXPOSURE_RATIO = 0.1;

const a = args();
const sample = a.sample;
if (!CAMERAS[sample]) throw new Error(`--sample must be one of ${Object.keys(CAMERAS).join(', ')}`);
const work = path.resolve(a.work);
const files = path.join(work, 'files');
mkdirs(files);

const checks = new Checks();
const browser = await browserWithWebGL();
const server = await serve({ files });
const context = { browser, server, checks, view: a.view, work };
const rows = [];
try {
  for (const geometry of GEOMETRIES) {
    const name = `${sample}-${geometry}`;
    convert(
      a.curvify,
      path.join(repo, 'samples', `${sample}.glb`),
      path.join(files, `${name}.glb`),
      geometry,
    );
    const front = CAMERAS[sample];
    const views = [['front', front]];
    if (geometry === 'elliptic') {
      const back = front.eye.map((e, i) => 2 * e - front.target[i]);
      views.push(['back', { ...front, target: back }]);
    }
    for (const [label, cam] of views) {
      const id = `${name}-${label}`;
      const flags = {
        size: SIZE,
        eye: cam.eye.join(','),
        target: cam.target.join(','),
        fov: cam.fov,
      };
      // Draws the geodesic bounding balls culled (the agreement covers them: none was visible).
      const inspect = (page) =>
        page.evaluate(() => {
          const draws = window.curvify.state.space.draws;
          return {
            culled: draws.reduce(
              (n, d) => n + d.objects.filter((o) => o.userData.inFrustum === false).length,
              0,
            ),
            drawn: draws.reduce((n, d) => n + d.objects.length, 0),
          };
        });
      const m = await compareWithView(context, {
        id,
        src: `/files/${name}.glb`,
        file: path.join(files, `${name}.glb`),
        flags,
        exposureTolerance: MAX_EXPOSURE_RATIO,
        inspect,
      });
      if (!m) continue;
      const refCoverage = compare(m.ref, m.ref, BACKGROUND).coverage;
      rows.push({ id, ...m, ...m.extra, refCoverage });
      checks.expect(
        refCoverage >= 0.005,
        `${id}: curvify-view's image is (nearly) empty (${(100 * refCoverage).toFixed(2)}%)`,
      );
      if (label === 'back')
        checks.expect(
          m.coverage >= 0.005,
          `${id}: the antipodal image covers only ${(100 * m.coverage).toFixed(2)}%`,
        );
    }
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(
  '| view | IoU | mean diff | p99 diff | web coverage | curvify-view coverage | culled | exposure web / curvify-view |',
);
console.log('|---|---|---|---|---|---|---|---|');
const fixed = (x) => (typeof x === 'number' ? x.toFixed(3) : '-');
for (const r of rows)
  console.log(
    `| ${r.id} | ${r.iou.toFixed(4)} | ${r.mean.toFixed(2)} | ${r.p99} | ${(100 * r.coverage).toFixed(1)}% | ${(100 * r.refCoverage).toFixed(1)}% | ${r.culled} of ${r.drawn} | ${fixed(r.exposure)} / ${fixed(r.viewExposure)} |`,
  );
checks.finish();
