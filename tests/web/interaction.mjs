// The web viewer as a user meets it, in headless Chromium: a file opened by the file picker and
// by drag and drop, flying (W forward then S back by the same steps restores the picture;
// dragging looks around), the same picture 12 curvature radii out, Space playing the camera path
// and a skin, scripts/web.sh (its URL opens, TERM stops it), the extension's version (a newer
// one is read with a warning), the error titles (a Euclidean file, bad query parameters, a
// missing file, version 0, an unknown mapping), and the plugin's math against the converter's: the object rule T(exp(t / R)) Rot(r) of every node's
// fallback translation and rotation gives its stored isometry.
//
//   node tests/web/interaction.mjs --curvify PATH --samples PATH (curvify-samples) --work DIR
import { execFileSync, spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

import * as K from '../../web/src/math.js';
import { openViewer, pixels, serve } from '../../web/test/browser.mjs';
import { compare, srgb8 } from '../../web/test/images.mjs';
import { args, browserWithWebGL, Checks, convert, editGlb, mkdirs, repo } from './common.mjs';

const a = args();
const work = path.resolve(a.work);
const files = path.join(work, 'files');
mkdirs(files);
const checks = new Checks();
const BACKGROUND = srgb8([0.05, 0.05, 0.06]);

// ---- the plugin's object rule against the converter's stored node isometries ----------------
function glbJson(file) {
  const b = fs.readFileSync(file);
  return JSON.parse(b.subarray(20, 20 + b.readUInt32LE(12)).toString('utf8'));
}
for (const geometry of ['elliptic', 'spherical', 'hyperbolic']) {
  for (const sample of ['lattice', 'lego', 'museum', 'space']) {
    const file = path.join(files, `${sample}-${geometry}.glb`);
    convert(a.curvify, path.join(repo, 'samples', `${sample}.glb`), file, geometry);
    const json = glbJson(file);
    const root = json.extensions.CURVIFY_curved_space;
    checks.expect(
      root.placement === 'object',
      `${sample}-${geometry}: placement ${root.placement}`,
    );
    let worst = 0,
      missing = 0;
    for (const node of json.nodes) {
      const stored = node.extensions?.CURVIFY_curved_space?.matrix;
      if (!Array.isArray(stored)) {
        ++missing;
        continue;
      }
      const t = node.translation || [0, 0, 0],
        r = node.rotation || [0, 0, 0, 1];
      const M = K.nodeIsometry(geometry, t, r, root.radius);
      for (let i = 0; i < 16; ++i) worst = Math.max(worst, Math.abs(M[i] - stored[i]));
    }
    checks.expect(missing === 0, `${sample}-${geometry}: ${missing} nodes without a matrix`);
    checks.expect(
      worst < 1e-12,
      `${sample}-${geometry}: object rule differs from the stored matrices by ${worst}`,
    );
  }
}

const browser = await browserWithWebGL();
const server = await serve({ files });
const camera = { eye: '3,2.2,5', target: '0,0,0', size: '320x240' };
try {
  // ---- opening files: picker and drop -------------------------------------------------------
  {
    // Without src the page waits for a file: the title stays 'curvify'.
    const { page, title } = await openViewer(browser, server.url, {}, { wait: false });
    checks.expect(title === 'curvify', `without src the title is '${title}'`);
    checks.expect(
      await page.$eval('#open', (e) => e.classList.contains('shown')),
      'the open prompt is shown',
    );
    const input = await page.$('#file');
    await input.uploadFile(path.join(files, 'lattice-hyperbolic.glb'));
    await page.waitForFunction(() => /^curvify: (drawn|error)/.test(document.title), {
      timeout: 120000,
    });
    checks.expect(
      (await page.title()) === 'curvify: drawn',
      `picked file: '${await page.title()}'`,
    );
    const status = await page.$eval('#status', (e) => e.textContent);
    checks.expect(
      /lattice-hyperbolic\.glb.*hyperbolic, R = /.test(status),
      `picked file: status '${status}'`,
    );

    await page.evaluate(async () => {
      const blob = await (await fetch('/files/museum-elliptic.glb')).blob();
      const data = new DataTransfer();
      data.items.add(new File([blob], 'museum-elliptic.glb'));
      document.dispatchEvent(
        new DragEvent('drop', {
          dataTransfer: data,
          bubbles: true,
          cancelable: true,
        }),
      );
    });
    await page.waitForFunction(() => /^curvify: (drawn|error)/.test(document.title), {
      timeout: 120000,
    });
    checks.expect(
      (await page.title()) === 'curvify: drawn',
      `dropped file: '${await page.title()}'`,
    );
    const dropped = await page.$eval('#status', (e) => e.textContent);
    checks.expect(
      /museum-elliptic\.glb.*elliptic/.test(dropped),
      `dropped file: status '${dropped}'`,
    );
    await page.close();
  }

  // ---- flying -------------------------------------------------------------------------------
  {
    const { page, title, errors } = await openViewer(browser, server.url, {
      src: '/files/lattice-hyperbolic.glb',
      ...camera,
    });
    checks.expect(
      title === 'curvify: drawn' && errors.length === 0,
      `fly: '${title}' ${errors.join(' | ')}`,
    );
    const start = await pixels(page);
    await page.evaluate(() => window.curvify.step(0)); // the frame loop no longer moves
    await page.keyboard.down('KeyW');
    await page.evaluate(() => window.curvify.step(30));
    await page.keyboard.up('KeyW');
    const forward = await pixels(page);
    await page.keyboard.down('KeyS');
    await page.evaluate(() => window.curvify.step(30));
    await page.keyboard.up('KeyS');
    const back = await pixels(page);
    const grown = compare(forward, start, BACKGROUND);
    checks.expect(
      grown.coverage > 1.2 * compare(start, start, BACKGROUND).coverage,
      `flying forward grows the lattice: coverage ${grown.coverage.toFixed(3)}`,
    );
    const restored = compare(back, start, BACKGROUND);
    checks.expect(
      restored.iou > 0.999 && restored.mean < 0.1,
      `flying back restores the picture: IoU ${restored.iou.toFixed(4)}, mean ${restored.mean.toFixed(3)}`,
    );
    // Looking: a drag to the right turns the view to the left.
    const box = await page.$eval('canvas', (c) => {
      const r = c.getBoundingClientRect();
      return [r.x, r.y, r.width, r.height];
    });
    await page.mouse.move(box[0] + box[2] / 2, box[1] + box[3] / 2);
    await page.mouse.down();
    await page.mouse.move(box[0] + box[2] / 2 + 60, box[1] + box[3] / 2, {
      steps: 4,
    });
    await page.mouse.up();
    await page.evaluate(() => window.curvify.step(1));
    const turned = compare(await pixels(page), start, BACKGROUND);
    checks.expect(
      turned.iou < 0.9,
      `dragging turns the view: IoU with the start ${turned.iou.toFixed(3)}`,
    );
    const isometry = await page.evaluate(() => {
      const s = window.curvify.state;
      const C = s.view.worldFromCamera,
        J = [1, 1, 1, -1];
      let worst = 0;
      for (let i = 0; i < 4; ++i)
        for (let j = 0; j < 4; ++j) {
          let sum = 0;
          for (let k = 0; k < 4; ++k) sum += C[i * 4 + k] * J[k] * C[j * 4 + k];
          worst = Math.max(worst, Math.abs(sum - (i === j ? J[i] : 0)));
        }
      return worst;
    });
    checks.expect(
      isometry < 1e-12,
      `the camera stays an isometry after flying: |C^T J C - J| = ${isometry}`,
    );
    await page.close();
  }

  // ---- far from the origin: the same picture 12 curvature radii out -------------------------
  {
    // The whole scene, and a camera, moved by one isometry M, 12 R out along x: every matrix the
    // file stores then has entries near cosh 12 = 81,000, yet V * C * F composed in double is
    // the same as at the origin, and so is the image (docs/engine.md, Precision).
    const g = 'hyperbolic';
    const json0 = glbJson(path.join(files, 'lattice-hyperbolic.glb'));
    const R = json0.extensions.CURVIFY_curved_space.radius;
    const E = (x) =>
      K.expMap(
        g,
        x.map((c) => c / R),
      );
    const C = K.lookAt(
      g,
      E([3, 2.2, 5]),
      E([0, 0, 0]),
      K.transportFromOrigin(g, E([3, 2.2, 5]), [0, 1, 0]),
    );
    const M = K.nodeIsometry(g, [12 * R, 0, 0], [0, 0, 0, 1], R);
    const addCamera = (json, parent) => {
      json.cameras = [
        ...(json.cameras || []),
        { type: 'perspective', perspective: { yfov: 0.8, znear: 0.05 } },
      ];
      json.nodes.push({
        name: 'probe',
        camera: json.cameras.length - 1,
        extensions: { CURVIFY_curved_space: { matrix: Array.from(C) } },
      });
      const index = json.nodes.length - 1;
      if (parent === undefined) json.scenes[0].nodes.push(index);
      else (json.nodes[parent].children = json.nodes[parent].children || []).push(index);
    };
    const source = path.join(files, 'lattice-hyperbolic.glb');
    editGlb(source, path.join(files, 'near.glb'), (json) => addCamera(json));
    editGlb(source, path.join(files, 'far.glb'), (json) => {
      json.nodes.push({
        name: 'far_root',
        translation: [12 * R, 0, 0],
        children: json.scenes[0].nodes,
        extensions: { CURVIFY_curved_space: { matrix: Array.from(M) } },
      });
      json.scenes[0].nodes = [json.nodes.length - 1];
      addCamera(json, json.nodes.length - 1);
    });
    const images = [];
    for (const name of ['near', 'far']) {
      const { page, title, errors } = await openViewer(browser, server.url, {
        src: `/files/${name}.glb`,
        camera: 'probe',
        size: '320x240',
      });
      checks.expect(
        title === 'curvify: drawn' && !errors.length,
        `${name}: '${title}' ${errors.join(' | ')}`,
      );
      images.push(await pixels(page));
      await page.close();
    }
    const far = compare(images[1], images[0], BACKGROUND);
    checks.expect(
      compare(images[0], images[0], BACKGROUND).coverage > 0.05,
      'the probe camera sees the lattice',
    );
    checks.expect(
      far.iou > 0.999 && far.mean < 0.5,
      `12 R out the picture is the same: IoU ${far.iou.toFixed(4)}, mean ${far.mean.toFixed(3)}`,
    );
  }

  // ---- animations ---------------------------------------------------------------------------
  // Space plays the file's animations: the picture `ms` milliseconds after pressing it against
  // the one before, and the animation time reached.
  const play = async (what, query, ms) => {
    const { page, title } = await openViewer(browser, server.url, { size: '320x240', ...query });
    checks.expect(title === 'curvify: drawn', `${what}: '${title}'`);
    const before = await pixels(page);
    await page.keyboard.press('Space');
    await new Promise((resolve) => setTimeout(resolve, ms));
    const moved = compare(await pixels(page), before, BACKGROUND);
    const time = await page.evaluate(() => window.curvify.state.space.time);
    await page.close();
    console.log(`${what}: played to t = ${time.toFixed(2)} s, IoU ${moved.iou.toFixed(4)}`);
    return moved;
  };
  {
    // A file camera follows its path (space: 'flyby').
    convert(
      a.curvify,
      path.join(repo, 'samples', 'space.glb'),
      path.join(files, 'space-hyperbolic.glb'),
      'hyperbolic',
    );
    const moved = await play(
      'camera path',
      { src: '/files/space-hyperbolic.glb', camera: 'flyby' },
      1500,
    );
    checks.expect(
      moved.mean > 1,
      `Space plays the camera path: mean change ${moved.mean.toFixed(2)}`,
    );
  }
  {
    // A skin: curvify-samples' column, bending from t = 0 to 1 s.
    const scenes = path.join(work, 'scenes');
    mkdirs(scenes);
    execFileSync(a.samples, [scenes, 'skinned', '--features', '--gltf']);
    convert(
      a.curvify,
      path.join(scenes, 'skinned.gltf'),
      path.join(files, 'skinned-hyperbolic.glb'),
      'hyperbolic',
    );
    const moved = await play('skin', { src: '/files/skinned-hyperbolic.glb' }, 1000);
    checks.expect(moved.iou < 0.97, `Space plays the skin: IoU ${moved.iou.toFixed(4)} to t = 0`);
  }

  // ---- scripts/web.sh: serves the page and the file, prints the URL ------------------------
  {
    const child = spawn(
      'bash',
      [path.join(repo, 'scripts', 'web.sh'), path.join(files, 'lattice-hyperbolic.glb')],
      {
        stdio: ['ignore', 'pipe', 'pipe'],
      },
    );
    const url = await new Promise((resolve, reject) => {
      let out = '';
      child.stdout.on('data', (d) => {
        out += d;
        if (out.includes('\n')) resolve(out.split('\n')[0]);
      });
      child.on('exit', (code) => reject(new Error(`web.sh exited with ${code}`)));
      setTimeout(() => reject(new Error('web.sh printed no URL in 60 s')), 60000);
    });
    checks.expect(
      /^http:\/\/127\.0\.0\.1:\d+\/viewer\.html\?src=files\/lattice-hyperbolic\.glb$/.test(url),
      `web.sh printed '${url}'`,
    );
    const page = await browser.newPage();
    await page.goto(url);
    await page.waitForFunction(() => /^curvify: (drawn|error)/.test(document.title), {
      timeout: 120000,
    });
    checks.expect(
      (await page.title()) === 'curvify: drawn',
      `web.sh's page: '${await page.title()}'`,
    );
    await page.close();
    const exited = new Promise((resolve) =>
      child.on('exit', (code, signal) => resolve(code ?? signal)),
    );
    child.kill('SIGTERM');
    checks.expect((await exited) === 0, 'web.sh stops on TERM with exit code 0');
  }

  // ---- errors -------------------------------------------------------------------------------
  fs.copyFileSync(path.join(repo, 'samples', 'lattice.glb'), path.join(files, 'lattice.glb'));
  const version = (v) => (json) => (json.extensions.CURVIFY_curved_space.version = v);
  const source = path.join(files, 'lattice-hyperbolic.glb');
  editGlb(source, path.join(files, 'version-0.glb'), version(0));
  editGlb(source, path.join(files, 'version-99.glb'), version(99));
  editGlb(
    source,
    path.join(files, 'mapping.glb'),
    (json) => (json.extensions.CURVIFY_curved_space.mapping = 'gnomonic'),
  );
  {
    // A newer version is read as the newest known, with a warning (docs/format.md).
    const page = await browser.newPage();
    const warnings = [];
    page.on('console', (m) => m.type() === 'warn' && warnings.push(m.text()));
    await page.goto(`${server.url}/viewer.html?src=/files/version-99.glb`);
    await page.waitForFunction(() => /^curvify: (drawn|error)/.test(document.title), {
      timeout: 120000,
    });
    checks.expect((await page.title()) === 'curvify: drawn', `version 99: '${await page.title()}'`);
    checks.expect(
      warnings.some((w) => /version 99 is newer than this reader knows \(3\)/.test(w)),
      `version 99: no warning among ${JSON.stringify(warnings)}`,
    );
    await page.close();
  }
  const cases = [
    [{ src: '/files/lattice.glb' }, /^curvify: error: lattice\.glb: not a curved-space file/],
    [
      { src: '/files/lattice-hyperbolic.glb', fov: '500' },
      /^curvify: error: fov must be in \(0, 180\) degrees$/,
    ],
    [
      { src: '/files/lattice-hyperbolic.glb', eye: '1,2' },
      /^curvify: error: eye wants 3 comma-separated numbers/,
    ],
    [{ src: '/files/lattice-hyperbolic.glb', camera: 'nope' }, /^curvify: error: no camera 'nope'/],
    [{ src: '/files/missing.glb' }, /^curvify: error: /],
    [
      { src: '/files/version-0.glb' },
      /^curvify: error: CURVIFY_curved_space\.version must be a positive integer$/,
    ],
    [
      { src: '/files/mapping.glb' },
      /^curvify: error: CURVIFY_curved_space\.mapping 'gnomonic' is not supported/,
    ],
  ];
  for (const [query, want] of cases) {
    const { page, title } = await openViewer(browser, server.url, query);
    checks.expect(want.test(title), `${JSON.stringify(query)}: title '${title}'`);
    await page.close();
  }
} finally {
  await browser.close();
  await server.close();
}
checks.finish();
