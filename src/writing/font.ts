/**
 * Arm3R's single-stroke font: digits, capital letters and basic punctuation drawn as pen
 * polylines, designed for this project (font.json; not derived from any other font's data).
 *
 * Em box: the baseline is y = 0 and the cap height is y = 1; x runs from the glyph's left edge
 * (ink starts at x = 0). `advance` is how far the pen origin moves to the next glyph and includes
 * the space between letters (0.22 em). Commas and the tail of Q go below the baseline.
 *
 * Each stroke in the file is a string "x,y x,y ..." (em units, 3 decimals); round parts are
 * polygons with a vertex every 15 degrees of the arc. A stroke of one point is a dot.
 *
 * Lower-case letters are written as their capitals (the font has no lower case).
 *
 * The second font, HERSHEY_SIMPLEX (hershey-simplex.json), is Dr. A. V. Hershey's Simplex Roman
 * (U.S. National Bureau of Standards, 1967; public domain), the single-stroke face pen plotters
 * use, with every printable ASCII character 0x20-0x7E, lower case included. Its file keeps integer
 * Hershey units (unitsPerEm 21: the cap height), the left bound of each glyph at x = 0 and the
 * advance from the Hershey left and right bounds, so letters sit as Hershey spaced them; where it
 * came from and how it was converted is in the file itself and in scripts/hershey-font.mjs.
 */
import fontData from './font.json';
import hersheyData from './hershey-simplex.json';
import { InputError } from '../errors';
import type { Point } from './geometry';

export interface Glyph {
  /** Pen origin step to the next glyph, em. */
  readonly advance: number;
  /** Polylines in em units, baseline y = 0, cap height 1. */
  readonly strokes: readonly (readonly Point[])[];
}

export interface Font {
  readonly name: string;
  readonly capHeight: number;
  readonly glyphs: ReadonlyMap<string, Glyph>;
}

interface FontFile {
  name: string;
  capHeight: number;
  /** File units per em (default 1): coordinates and advances are divided by it. */
  unitsPerEm?: number;
  glyphs: Record<string, { advance: number; strokes: string[] }>;
}

/**
 * Parses and checks a font file (the format of font.json; coordinates and advances in em, or in
 * units of 1/unitsPerEm em). Returns em units. @throws InputError naming the glyph.
 */
export function parseFont(file: unknown): Font {
  const f = file as FontFile;
  if (!f || typeof f !== 'object' || typeof f.glyphs !== 'object' || f.glyphs === null)
    throw new InputError('a font must be {name, capHeight, glyphs: {char: {advance, strokes}}}', 'font');
  const units = f.unitsPerEm ?? 1;
  if (!(typeof units === 'number' && units >= 1 && units <= 10000))
    throw new InputError(`font unitsPerEm must be a number from 1 to 10000, got ${units}`, 'font');
  const glyphs = new Map<string, Glyph>();
  for (const [ch, g] of Object.entries(f.glyphs)) {
    const where = `font glyph '${ch}'`;
    if ([...ch].length !== 1) throw new InputError(`${where}: a glyph key must be one character`, 'font');
    const advance = typeof g.advance === 'number' ? g.advance / units : NaN;
    if (!(advance > 0 && advance < 10))
      throw new InputError(`${where}: advance must be a number of em in (0, 10), got ${g.advance}`, 'font');
    if (!Array.isArray(g.strokes))
      throw new InputError(`${where}: strokes must be a list of "x,y x,y" strings`, 'font');
    const strokes = g.strokes.map((s, si) => {
      const pts = String(s)
        .trim()
        .split(/\s+/)
        .map((pair) => pair.split(',').map((v) => Number(v) / units));
      for (const p of pts) {
        if (p.length !== 2 || !p.every((v) => Number.isFinite(v) && Math.abs(v) <= 10))
          throw new InputError(
            `${where}: stroke ${si} has a point that is not "x,y" in em: ${s.slice(0, 40)}`,
            'font',
          );
      }
      return Object.freeze(pts.map(([x, y]) => Object.freeze([x!, y!] as const))) as readonly Point[];
    });
    glyphs.set(ch, Object.freeze({ advance, strokes: Object.freeze(strokes) }));
  }
  return Object.freeze({ name: String(f.name), capHeight: Number(f.capHeight) || 1, glyphs });
}

/** The built-in font (font.json): capitals, digits and basic punctuation. */
export const DEFAULT_FONT: Font = parseFont(fontData);

/** Hershey Simplex Roman (hershey-simplex.json): all printable ASCII, lower case included. */
export const HERSHEY_SIMPLEX: Font = parseFont(hersheyData);

/** The fonts the Writing panel offers, by id; `arm3r` is the default. */
export const FONTS = Object.freeze({ arm3r: DEFAULT_FONT, hershey: HERSHEY_SIMPLEX });
export type FontId = keyof typeof FONTS;

function codePoint(ch: string): string {
  return 'U+' + ch.codePointAt(0)!.toString(16).toUpperCase().padStart(4, '0');
}

/** What describeCharset adds: the accents composed (see composeAccented). */
const ACCENTS_NOTE =
  ', and letters with accents (á à â ä ã å ç č and the like, as in Müller, José, Peña, François)';

/**
 * "0-9, A-Z, . , - + ..." : what the font has, in ranges, for messages; "every printable ASCII
 * character (space to ~)" for a font that has them all.
 */
export function describeCharset(font: Font = DEFAULT_FONT): string {
  const chars = [...font.glyphs.keys()];
  const parts: string[] = [];
  const has = (a: string, b: string) => {
    for (let c = a.charCodeAt(0); c <= b.charCodeAt(0); c++)
      if (!font.glyphs.has(String.fromCharCode(c))) return false;
    return true;
  };
  if (has(' ', '~')) return 'every printable ASCII character (space to ~)' + ACCENTS_NOTE;
  const ranged = new Set<string>();
  for (const [a, b] of [
    ['0', '9'],
    ['A', 'Z'],
    ['a', 'z'],
  ] as const) {
    if (has(a, b)) {
      parts.push(`${a}-${b}`);
      for (let c = a.charCodeAt(0); c <= b.charCodeAt(0); c++) ranged.add(String.fromCharCode(c));
    }
  }
  const rest = chars.filter((c) => !ranged.has(c) && c !== ' ');
  if (rest.length) parts.push(rest.join(' '));
  if (font.glyphs.has(' ')) parts.push('space');
  const capitalsOnly = has('A', 'Z') && !has('a', 'z');
  return (
    parts.join(', ') + (capitalsOnly ? ' (lower-case letters are written as capitals)' : '') + ACCENTS_NOTE
  );
}

/**
 * A text as the characters it is written in: each is one code point with the combining marks
 * that follow it (Unicode general category M: "e" + U+0301 is one character, as is "é"), so a
 * name typed with decomposed accents (macOS file names, some keyboards) is written as it reads.
 * A mark with nothing before it is a character of its own (and has no glyph). O(length).
 */
export function characters(text: string): string[] {
  const out: string[] = [];
  for (const cp of text) {
    if (out.length && COMBINING.test(cp) && out[out.length - 1] !== '\n') out[out.length - 1] += cp;
    else out.push(cp);
  }
  return out;
}

const COMBINING = /^\p{M}$/u;

/**
 * How a character (see {@link characters}) is looked up: itself, else its capital (a-z -> A-Z),
 * else an accented letter composed from its base letter and marks ({@link composeAccented}),
 * else missing.
 */
export function glyphFor(font: Font, ch: string): Glyph | undefined {
  return font.glyphs.get(ch) ?? font.glyphs.get(ch.toUpperCase()) ?? composeAccented(font, ch);
}

// ------------------------------------------------------------------------------ accents

/** Where a mark goes: above the letter's ink, below it (centred), or at its lower right (ogonek). */
type MarkPlace = 'above' | 'below' | 'below-right';

interface Mark {
  readonly place: MarkPlace;
  /**
   * Polylines in cap heights around the mark's anchor: x from the centre of the letter's ink, y
   * up from the anchor (above: from the top of the ink plus a gap; below: down from the bottom).
   * 'dot' is the font's own full stop, centred there (a point in ours, a small diamond in Hershey).
   */
  readonly strokes: readonly (readonly Point[] | 'dot')[];
}

const arc = (n: number, f: (t: number) => Point): Point[] =>
  Array.from({ length: n + 1 }, (_, i) => f(i / n));

/**
 * The combining marks Latin names need (Unicode 0300-0328), drawn as single strokes about 0.2 cap
 * heights tall and at most 0.32 wide. Above-marks start 0.08 cap heights over the letter's ink, so
 * a mark over a capital reaches about 1.3 cap heights and one over a lower-case letter stays near
 * the cap height; the cedilla and comma hang at most 0.3 below the baseline, like a descender.
 */
const MARKS: ReadonlyMap<string, Mark> = new Map<string, Mark>([
  [
    '\u0300',
    {
      place: 'above',
      strokes: [
        [
          [-0.1, 0.2],
          [0.06, 0],
        ],
      ],
    },
  ], // grave
  [
    '\u0301',
    {
      place: 'above',
      strokes: [
        [
          [-0.06, 0],
          [0.1, 0.2],
        ],
      ],
    },
  ], // acute
  [
    '\u0302',
    {
      place: 'above',
      strokes: [
        [
          [-0.14, 0],
          [0, 0.16],
          [0.14, 0],
        ],
      ],
    },
  ], // circumflex
  // tilde: one period of a sine, 0.32 wide and 0.12 tall
  [
    '\u0303',
    { place: 'above', strokes: [arc(12, (t) => [0.32 * t - 0.16, 0.06 + 0.06 * Math.sin(2 * Math.PI * t)])] },
  ],
  [
    '\u0304',
    {
      place: 'above',
      strokes: [
        [
          [-0.14, 0.04],
          [0.14, 0.04],
        ],
      ],
    },
  ], // macron
  // breve: the lower half of an ellipse
  [
    '\u0306',
    {
      place: 'above',
      strokes: [arc(8, (t) => [-0.13 * Math.cos(Math.PI * t), 0.15 - 0.13 * Math.sin(Math.PI * t)])],
    },
  ],
  ['\u0307', { place: 'above', strokes: ['dot'] }], // dot above
  ['\u0308', { place: 'above', strokes: ['dot', 'dot'] }], // diaeresis (two dots, placed apart below)
  // ring: a circle of radius 0.08 (a vertex every 30 degrees)
  [
    '\u030a',
    {
      place: 'above',
      strokes: [arc(12, (t) => [0.08 * Math.sin(2 * Math.PI * t), 0.08 + 0.08 * Math.cos(2 * Math.PI * t)])],
    },
  ],
  [
    '\u030b',
    {
      place: 'above',
      strokes: [
        [
          [-0.13, 0],
          [-0.04, 0.2],
        ],
        [
          [0.04, 0],
          [0.13, 0.2],
        ],
      ],
    },
  ], // double acute
  [
    '\u030c',
    {
      place: 'above',
      strokes: [
        [
          [-0.14, 0.16],
          [0, 0],
          [0.14, 0.16],
        ],
      ],
    },
  ], // caron
  [
    '\u0326',
    {
      place: 'below',
      strokes: [
        [
          [0.02, -0.06],
          [0.02, -0.12],
          [-0.04, -0.26],
        ],
      ],
    },
  ], // comma below
  [
    '\u0327',
    {
      place: 'below',
      strokes: [
        [
          [0, 0],
          [0, -0.08],
          [0.07, -0.11],
          [0.09, -0.17],
          [0.05, -0.22],
          [-0.06, -0.23],
        ],
      ],
    },
  ], // cedilla
  [
    '\u0328',
    {
      place: 'below-right',
      strokes: [
        [
          [0, 0],
          [-0.07, -0.08],
          [-0.06, -0.16],
          [0.03, -0.2],
        ],
      ],
    },
  ], // ogonek
]);

/** Gap between a letter's ink and a mark above it, cap heights. */
const MARK_GAP = 0.08;
/** Half the distance between the two dots of a diaeresis, cap heights. */
const DIAERESIS_HALF = 0.12;
/** At most this many marks on one letter (Vietnamese needs two); more is refused as missing. */
const MAX_MARKS = 2;

interface Ink {
  minX: number;
  maxX: number;
  minY: number;
  maxY: number;
}

function inkOf(strokes: readonly (readonly Point[])[]): Ink | null {
  let minX = Infinity,
    maxX = -Infinity,
    minY = Infinity,
    maxY = -Infinity;
  for (const s of strokes)
    for (const [x, y] of s) {
      minX = Math.min(minX, x);
      maxX = Math.max(maxX, x);
      minY = Math.min(minY, y);
      maxY = Math.max(maxY, y);
    }
  return minX === Infinity ? null : { minX, maxX, minY, maxY };
}

/**
 * An accented letter built from its base glyph and a stroke per mark. Unicode's canonical
 * decomposition (NFD) splits "Ü" into "U" + U+0308 (diaeresis) and "ç" into "c" + U+0327
 * (cedilla); the base is looked up as any letter is (so in our capitals-only font "é" is an É),
 * and each mark is drawn over the centre of the ink so far (stacked marks go one above the other).
 * A mark that does not fit over a narrow letter is scaled down about its anchor to stay between
 * the pen origin and the advance, so the letter keeps its width and spacing. Over a dotted i or j
 * (Hershey's lower case) the dot is left out under an accent, as type does. Undefined when the
 * character does not decompose to a letter the font has plus at most {@link MAX_MARKS} known marks.
 */
function composeAccented(font: Font, ch: string): Glyph | undefined {
  const parts = [...ch.normalize('NFD')];
  if (parts.length < 2 || parts.length > MAX_MARKS + 1) return undefined;
  const [base, ...marks] = parts as [string, ...string[]];
  if (!marks.every((m) => MARKS.has(m))) return undefined;
  const g = font.glyphs.get(base) ?? font.glyphs.get(base.toUpperCase());
  if (!g) return undefined;
  const em = font.capHeight;
  let strokes = g.strokes.slice();
  if ((base === 'i' || base === 'j') && MARKS.get(marks[0]!)!.place === 'above') {
    // The dot: the strokes lying wholly above the rest of the letter.
    const dotless = strokes.filter((s) => {
      const others = inkOf(strokes.filter((o) => o !== s));
      return !others || Math.min(...s.map((p) => p[1])) <= others.maxY;
    });
    if (dotless.length) strokes = dotless;
  }
  const dot = font.glyphs.get('.');
  const dotInk = dot ? inkOf(dot.strokes) : null;
  for (const m of marks) {
    const mark = MARKS.get(m)!;
    const ink = inkOf(strokes);
    if (!ink) return undefined; // a mark over a space
    const cx = (ink.minX + ink.maxX) / 2;
    const ax = mark.place === 'below-right' ? ink.maxX - 0.02 * em : cx;
    const ay = mark.place === 'above' ? ink.maxY + MARK_GAP * em : ink.minY;
    // The mark's own strokes in cap heights about the anchor; the two dots of a diaeresis apart.
    const local: Point[][] = [];
    mark.strokes.forEach((s, k) => {
      if (s !== 'dot') return local.push(s.map(([x, y]) => [x * em, y * em] as const));
      const dx = mark.strokes.length === 2 ? (k === 0 ? -DIAERESIS_HALF : DIAERESIS_HALF) * em : 0;
      if (!dot || !dotInk) return local.push([[dx, 0.04 * em]]);
      // The font's full stop, moved so its ink's lower middle sits on (dx, 0).
      const ox = (dotInk.minX + dotInk.maxX) / 2,
        oy = dotInk.minY;
      for (const d of dot.strokes) local.push(d.map(([x, y]) => [x - ox + dx, y - oy] as const));
    });
    // Scale about the anchor so the mark stays within [0, advance] horizontally.
    const li = inkOf(local)!;
    const room = Math.min(ax, g.advance - ax);
    const reach = Math.max(-li.minX, li.maxX);
    const k = reach > room ? Math.max(0, room) / reach : 1;
    for (const s of local)
      strokes.push(Object.freeze(s.map(([x, y]) => Object.freeze([ax + x * k, ay + y * k] as const))));
  }
  return Object.freeze({ advance: g.advance, strokes: Object.freeze(strokes) });
}

/**
 * Every character of `text` (see {@link characters}) the font cannot write (newlines allowed),
 * each once, in order of first appearance. One pass (a set of those seen), so 200 distinct
 * characters cost 200 look-ups, not 200 x 200.
 */
export function missingChars(text: string, font: Font = DEFAULT_FONT): string[] {
  const seen = new Set<string>();
  const out: string[] = [];
  for (const ch of characters(text)) {
    if (ch === '\n' || ch === '\r' || seen.has(ch)) continue;
    seen.add(ch);
    if (!glyphFor(font, ch)) out.push(ch);
  }
  return out;
}

/** How many missing characters a message names; the rest are counted ("and 12 more"). */
export const MISSING_NAMED = 5;

/** "no glyph for 'ä' (U+00E4); the font has 0-9, A-Z, ..." (naming at most MISSING_NAMED). */
export function missingMessage(missing: readonly string[], font: Font = DEFAULT_FONT): string {
  const list = missing
    .slice(0, MISSING_NAMED)
    .map((c) => `'${c === "'" ? "\\'" : c}' (${[...c].map(codePoint).join(' ')})`);
  const more = missing.length > MISSING_NAMED ? ` and ${missing.length - MISSING_NAMED} more` : '';
  return `no glyph for ${list.join(', ')}${more}; the font has ${describeCharset(font)}`;
}
