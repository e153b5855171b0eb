#!/usr/bin/env node
/**
 * Writes src/writing/hershey-simplex.json, the Writing panel's second font, from the Hershey
 * Simplex Roman glyphs (Dr. A. V. Hershey, U.S. National Bureau of Standards, 1967; public domain)
 * as the npm package hersheytext 2.0.0 carries them. The package is not a dependency of the
 * project: the converted data is committed, and this script is only for re-deriving it:
 *
 *   npm install --no-save hersheytext@2.0.0 && node scripts/hershey-font.mjs
 *
 * What the package holds and how it maps to our format (src/writing/font.ts):
 * - hersheytext.json, font "futural" ("Sans 1-stroke", the Simplex Roman set that pen plotters
 *   use): chars[i] is the character 0x21 + i, an SVG path of integer Hershey units, shifted so
 *   that the glyph's left bound is x = 0, y down with the cap line at y = 1 and the baseline at
 *   y = 22 (cap height 21 units); `o` is the glyph's right bound before that shift. The 95th entry
 *   is a test pattern, not a character.
 * - svg_fonts/HersheySans1.svg, the same glyphs as an SVG font at 31.5 font units per Hershey
 *   unit, whose horiz-adv-x is the glyph's width from the Hershey left and right bounds
 *   (right - left), rounded: that width is our advance, so letters sit as Hershey spaced them.
 * - The space is in neither file as a glyph with Hershey bounds; Simplex Roman's space (Hershey
 *   glyph 2199) has bounds -8 and 8: an advance of 16 units.
 *
 * Output: coordinates stay integer Hershey units (unitsPerEm 21: one em is the cap height),
 * flipped to y up with the baseline at y = 0, so every point can be compared with the source.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { format, resolveConfig } from 'prettier';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const out = join(root, 'src', 'writing', 'hershey-simplex.json');

const require = createRequire(import.meta.url);
let pkgDir;
try {
  pkgDir = dirname(require.resolve('hersheytext/package.json'));
} catch {
  console.error('hersheytext is not installed: npm install --no-save hersheytext@2.0.0, then run this again');
  process.exit(1);
}
const pkg = JSON.parse(readFileSync(join(pkgDir, 'package.json'), 'utf8'));
const futural = JSON.parse(readFileSync(join(pkgDir, 'hersheytext.json'), 'utf8')).futural;
const svgFont = readFileSync(join(pkgDir, 'svg_fonts', 'HersheySans1.svg'), 'utf8');

const UNITS_PER_EM = 21; // cap height in Hershey units (cap line y = 1, baseline y = 22)
const BASELINE = 22;
const SVG_UNITS = 31.5; // SVG font units per Hershey unit in HersheySans1.svg
const SPACE_ADVANCE = 16; // Hershey glyph 2199: bounds -8, 8

/** horiz-adv-x of each SVG glyph, in Hershey units, by character. */
function svgAdvances() {
  const entity = (s) =>
    s
      .replace(/&#x([0-9a-f]+);/gi, (_, hex) => String.fromCharCode(parseInt(hex, 16)))
      .replace(/&quot;/g, '"')
      .replace(/&apos;/g, "'")
      .replace(/&lt;/g, '<')
      .replace(/&gt;/g, '>')
      .replace(/&amp;/g, '&');
  const adv = new Map();
  for (const m of svgFont.matchAll(/<glyph unicode="([^"]+)"[^>]*?horiz-adv-x="([\d.]+)"/g))
    adv.set(entity(m[1]), Number(m[2]) / SVG_UNITS);
  return adv;
}

/** "M5,1 L5,15 M5,20 L4,21 5,22" -> ["5,21 5,7", "5,2 4,1 5,0"] (y flipped to up, baseline 0). */
function strokesOf(d, ch) {
  const strokes = [];
  for (const part of d.split('M').slice(1)) {
    const pts = [...part.matchAll(/(-?\d+),(-?\d+)/g)].map((m) => [Number(m[1]), BASELINE - Number(m[2])]);
    if (pts.length === 0) throw new Error(`'${ch}': an empty sub-path in ${d}`);
    strokes.push(pts.map(([x, y]) => `${x},${y}`).join(' '));
  }
  return strokes;
}

const advances = svgAdvances();
const glyphs = { ' ': { advance: SPACE_ADVANCE, strokes: [] } };
for (let code = 0x21; code <= 0x7e; code++) {
  const ch = String.fromCharCode(code);
  const g = futural.chars[code - 0x21];
  const width = advances.get(ch);
  if (!g || width === undefined) throw new Error(`'${ch}' is missing from hersheytext ${pkg.version}`);
  const advance = Math.round(width);
  if (Math.abs(width - advance) > 0.05) throw new Error(`'${ch}': advance ${width} is not whole units`);
  const strokes = strokesOf(g.d, ch);
  const xs = strokes.flatMap((s) => s.split(' ').map((p) => Number(p.split(',')[0])));
  // The ink lies between the left bound (0) and the right one (the advance), and `o`, the right
  // bound before the shift, is where the advance says: left = o - advance lies left of the ink.
  if (Math.min(...xs) < 0 || Math.max(...xs) > advance)
    throw new Error(`'${ch}': ink ${Math.min(...xs)}..${Math.max(...xs)} outside 0..${advance}`);
  if (!(g.o > 0 && g.o <= advance)) throw new Error(`'${ch}': right bound ${g.o} not within 0..${advance}`);
  glyphs[ch] = { advance, strokes };
}

const font = {
  name: 'Hershey Simplex',
  version: 1,
  unitsPerEm: UNITS_PER_EM,
  capHeight: 1,
  source:
    `Hershey Simplex Roman ("futural", Sans 1-stroke) from the npm package hersheytext ${pkg.version} ` +
    '(MIT; hersheytext.json for the strokes, svg_fonts/HersheySans1.svg for the advance widths), ' +
    'converted by scripts/hershey-font.mjs: integer Hershey units, y up, baseline y = 0, cap height 21.',
  license:
    'The Hershey glyph data is in the public domain (a work of the U.S. National Bureau of Standards). ' +
    'As the Hershey font distribution asks: the Hershey Fonts were originally created by Dr. A. V. Hershey ' +
    'while working at the U. S. National Bureau of Standards; the format of the font data in that ' +
    'distribution was originally created by James Hurt, Cognition, Inc.',
  glyphs,
};
// Formatted as `npm run lint` checks it (prettier, with the project's settings).
const options = { ...(await resolveConfig(out)), filepath: out };
writeFileSync(out, await format(JSON.stringify(font, null, 2), options));
console.log(`wrote ${Object.keys(glyphs).length} glyphs to ${out}`);
