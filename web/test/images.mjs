// Images for the web tests: PNG in and out (pngjs) and the comparison of two renderings.
import fs from 'node:fs';

import { PNG } from 'pngjs';

// { width, height, data: RGBA8, top row first }.
export function readPng(file) {
  const png = PNG.sync.read(fs.readFileSync(file));
  return {
    width: png.width,
    height: png.height,
    data: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length),
  };
}

// PNG bytes of { width, height, data: RGBA8, top row first }.
export function encodePng(image) {
  const png = new PNG({ width: image.width, height: image.height });
  Buffer.from(image.data.buffer, image.data.byteOffset, image.data.length).copy(png.data);
  return PNG.sync.write(png);
}

export function writePng(file, image) {
  fs.writeFileSync(file, encodePng(image));
}

// The silhouette: pixels whose colour differs from the background's by more than `threshold`
// in some channel (8-bit sRGB).
export function silhouette(image, background, threshold = 6) {
  const n = image.width * image.height;
  const mask = new Uint8Array(n);
  for (let i = 0; i < n; ++i) {
    const d = Math.max(
      Math.abs(image.data[4 * i] - background[0]),
      Math.abs(image.data[4 * i + 1] - background[1]),
      Math.abs(image.data[4 * i + 2] - background[2]),
    );
    mask[i] = d > threshold ? 1 : 0;
  }
  return mask;
}

// How far two renderings of one view agree:
//   iou    silhouette intersection over union (1 when neither shows anything);
//   mean   the mean absolute difference of the 8-bit sRGB channels over the union of the
//          silhouettes (0..255);
//   p99    the 99th percentile of the per-pixel largest channel difference there;
//   coverage  the silhouette's share of the image in `a`.
// `diff`, when given an image, receives |a - b| scaled by 4 for looking at.
export function compare(a, b, background, diff) {
  if (a.width !== b.width || a.height !== b.height)
    throw new Error(`sizes differ: ${a.width}x${a.height} and ${b.width}x${b.height}`);
  const ma = silhouette(a, background),
    mb = silhouette(b, background);
  let inter = 0,
    union = 0,
    sum = 0,
    inA = 0;
  const largest = [];
  for (let i = 0; i < ma.length; ++i) {
    inA += ma[i];
    if (ma[i] && mb[i]) ++inter;
    if (!(ma[i] || mb[i])) continue;
    ++union;
    let m = 0;
    for (let c = 0; c < 3; ++c) {
      const d = Math.abs(a.data[4 * i + c] - b.data[4 * i + c]);
      sum += d;
      m = Math.max(m, d);
    }
    largest.push(m);
  }
  if (diff) {
    diff.width = a.width;
    diff.height = a.height;
    diff.data = new Uint8Array(a.data.length);
    for (let i = 0; i < a.data.length; ++i)
      diff.data[i] = (i & 3) === 3 ? 255 : Math.min(255, 4 * Math.abs(a.data[i] - b.data[i]));
  }
  largest.sort((x, y) => x - y);
  return {
    iou: union ? inter / union : 1,
    mean: union ? sum / (3 * union) : 0,
    p99: largest.length ? largest[Math.floor(0.99 * (largest.length - 1))] : 0,
    coverage: inA / ma.length,
  };
}

// The 8-bit sRGB value of a linear background colour, as curvify-view writes it.
export function srgb8(linear) {
  return linear.map((c) => {
    const x = Math.min(Math.max(c, 0), 1);
    return Math.round(255 * (x <= 0.0031308 ? 12.92 * x : 1.055 * Math.pow(x, 1 / 2.4) - 0.055));
  });
}
