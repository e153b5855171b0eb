// Draws the app's icons (web/public/icons/): the 3R arm, three links from a base, on the page's
// accent blue. Run once after changing the drawing (`node tools/pwa-icons.mjs`); the PNGs are
// committed, so a build needs nothing but this repository. No image library: the shapes are
// thick line segments and discs, each pixel covered by its distance to the nearest shape (a
// one-pixel ramp is the anti-aliasing), written as an 8-bit RGBA PNG with node's zlib.
import { deflateSync } from 'node:zlib';
import { writeFileSync } from 'node:fs';

const OUT = new URL('../web/public/icons/', import.meta.url);
const BG = [0x25, 0x63, 0xeb];
const FG = [0xff, 0xff, 0xff];
const PEN = [0xfb, 0xbf, 0x24];

/** The arm in a unit square (0..1, y down): base, shoulder, elbow, wrist, pen. */
const JOINTS = [
  [0.3, 0.78],
  [0.42, 0.42],
  [0.72, 0.3],
  [0.74, 0.56],
];

function segDist(px, py, [ax, ay], [bx, by]) {
  const dx = bx - ax;
  const dy = by - ay;
  const t = Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)));
  return Math.hypot(px - ax - t * dx, py - ay - t * dy);
}

/** RGBA pixels of the icon at `size` px; `inset` shrinks the drawing (maskable safe zone). */
function draw(size, inset, rounded) {
  const px = new Uint8Array(size * size * 4);
  const s = (v) => inset + v * (1 - 2 * inset);
  const pts = JOINTS.map(([x, y]) => [s(x) * size, s(y) * size]);
  const w = size * 0.075 * (1 - 2 * inset);
  const r = size * 0.2;
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const cx = x + 0.5;
      const cy = y + 0.5;
      // The background: a rounded square (or the full square for maskable icons).
      let bgA = 1;
      if (rounded) {
        const qx = Math.max(r - cx, 0, cx - (size - r));
        const qy = Math.max(r - cy, 0, cy - (size - r));
        bgA = Math.max(0, Math.min(1, r - Math.hypot(qx, qy) + 0.5));
      }
      let d = Infinity;
      for (let i = 0; i + 1 < pts.length; i++) d = Math.min(d, segDist(cx, cy, pts[i], pts[i + 1]) - w / 2);
      for (const p of pts.slice(0, 3)) d = Math.min(d, Math.hypot(cx - p[0], cy - p[1]) - w * 0.85);
      const base = Math.max(Math.abs(cx - pts[0][0]) - w * 2, Math.abs(cy - pts[0][1] - w * 1.2) - w * 0.6);
      d = Math.min(d, base);
      const armA = Math.max(0, Math.min(1, 0.5 - d));
      const penD = Math.hypot(cx - pts[3][0], cy - pts[3][1]) - w * 0.75;
      const penA = Math.max(0, Math.min(1, 0.5 - penD));
      const c = BG.map((b, k) => b + (FG[k] - b) * armA);
      const c2 = c.map((v, k) => v + (PEN[k] - v) * penA);
      const o = (y * size + x) * 4;
      px.set([...c2.map((v) => Math.round(v)), Math.round(255 * bgA)], o);
    }
  }
  return px;
}

const CRC = new Int32Array(256).map((_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c;
});
function crc32(buf) {
  let c = -1;
  for (const b of buf) c = CRC[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ -1) >>> 0;
}
function chunk(type, data) {
  const out = Buffer.alloc(12 + data.length);
  out.writeUInt32BE(data.length, 0);
  out.write(type, 4, 'latin1');
  Buffer.from(data).copy(out, 8);
  out.writeUInt32BE(crc32(out.subarray(4, 8 + data.length)), 8 + data.length);
  return out;
}
function png(size, rgba) {
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(size, 0);
  ihdr.writeUInt32BE(size, 4);
  ihdr.set([8, 6, 0, 0, 0], 8); // 8 bits, RGBA, deflate, no filter, no interlace
  const raw = Buffer.alloc(size * (size * 4 + 1));
  for (let y = 0; y < size; y++)
    Buffer.from(rgba.buffer, y * size * 4, size * 4).copy(raw, y * (size * 4 + 1) + 1);
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk('IHDR', ihdr),
    chunk('IDAT', deflateSync(raw, { level: 9 })),
    chunk('IEND', Buffer.alloc(0)),
  ]);
}

for (const [name, size, inset, rounded] of [
  ['icon-192.png', 192, 0.06, true],
  ['icon-512.png', 512, 0.06, true],
  // Maskable: the launcher crops to a circle or squircle within the central 80%.
  ['icon-maskable-512.png', 512, 0.16, false],
  ['apple-touch-icon.png', 180, 0.06, false],
  ['favicon-32.png', 32, 0.02, true],
]) {
  writeFileSync(new URL(name, OUT), png(size, draw(size, inset, rounded)));
}
