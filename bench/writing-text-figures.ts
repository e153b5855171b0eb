/**
 * What the writing text cap (WRITING_MAX_TEXT_CHARS) costs, in CPU time (process.cpuUsage: on a
 * shared machine the wall clock mostly measures the wait for a core):
 * `node --expose-gc --import tsx bench/writing-text-figures.ts` (without --expose-gc the heap
 * column is left out). Refusals: text past the cap (300,000 digits, 10^6 newlines, 30,000
 * distinct characters without a glyph) and 200 characters none of which has a glyph. Accepted:
 * the layout of 200 characters, and the whole build (layout, reach, plan; what the page's planning
 * worker does) of the largest text the page accepts, 200 characters in 8 lines of 0.5 cm letters
 * at (0, 15) cm, in both fonts. Each figure is the median of the runs after the first; the heap is
 * what the result keeps (heapUsed after a collection with the result alive, minus before).
 */
import { loadavg } from 'node:os';
import { cpuNs } from './cpu-clock';
import { PAPER } from '../src/arm';
import { DEFAULT_AREA, DEFAULT_STYLE, FONTS, WRITING_MAX_TEXT_CHARS, layoutText } from '../src/writing';
import { buildWriting, type WritingRequest } from '../src/writing/job';

const gc = (globalThis as { gc?: () => void }).gc;
const load = () =>
  loadavg()
    .map((l) => l.toFixed(1))
    .join(', ');

/** The result of the run being measured, kept alive until the heap is read. */
let _sink: unknown = null;

function measure(runs: number, f: () => unknown): { ms: number; heapMb: number | null } {
  const xs: number[] = [];
  let heap: number | null = null;
  for (let i = 0; i < runs; i++) {
    gc?.();
    const h0 = process.memoryUsage().heapUsed;
    const t = cpuNs();
    try {
      _sink = f();
    } catch (e) {
      _sink = e; // a refusal: its cost is what is measured
    }
    xs.push((cpuNs() - t) / 1e6);
    if (gc) {
      gc();
      heap = (process.memoryUsage().heapUsed - h0) / 2 ** 20;
    }
    _sink = null;
  }
  const s = xs.slice(1).sort((a, b) => a - b);
  return { ms: s[s.length >> 1]!, heapMb: heap };
}

const names = 'Müller José Peña Zoë Ångström François ';
/** 200 characters: 8 lines of 24 (and 7 newlines), names with accents. */
const largest = Array.from({ length: 8 }, (_, i) => names.repeat(4).slice(i * 7, i * 7 + 24))
  .join('\n')
  .padEnd(WRITING_MAX_TEXT_CHARS, 'o')
  .slice(0, WRITING_MAX_TEXT_CHARS);
const request = (text: string, font: 'arm3r' | 'hershey'): WritingRequest => ({
  source: { kind: 'text', text, font },
  area: { x: 0, y: 15, angle: 0, letterHeight: 0.5 },
  phi: 'auto',
  corners: 'blend',
  start: PAPER.home,
});
const cjk = (n: number) => Array.from({ length: n }, (_, i) => String.fromCodePoint(0x4e00 + i)).join('');
// The inputs are made before they are measured.
const digits = '7'.repeat(300_000),
  newlines = '\n'.repeat(1_000_000),
  cjk30k = cjk(30_000),
  cjk200 = cjk(200);

const cases: [string, number, () => unknown][] = [
  ['300,000 digits (refused: too long)', 20, () => layoutText(digits, DEFAULT_AREA, DEFAULT_STYLE)],
  ['10^6 newlines (refused: too long)', 20, () => layoutText(newlines, DEFAULT_AREA, DEFAULT_STYLE)],
  [
    '30,000 distinct characters without a glyph (refused: too long)',
    20,
    () => layoutText(cjk30k, DEFAULT_AREA, DEFAULT_STYLE),
  ],
  [
    '200 distinct characters without a glyph (refused: five named)',
    20,
    () => layoutText(cjk200, DEFAULT_AREA, DEFAULT_STYLE),
  ],
  [
    'layout of the largest text, Arm3R',
    20,
    () => layoutText(largest, DEFAULT_AREA, DEFAULT_STYLE, FONTS.arm3r),
  ],
  [
    'layout of the largest text, Hershey',
    20,
    () => layoutText(largest, DEFAULT_AREA, DEFAULT_STYLE, FONTS.hershey),
  ],
  [
    'build of the largest text (layout, reach, plan), Arm3R',
    6,
    () => buildWriting(PAPER, request(largest, 'arm3r')),
  ],
  [
    'build of the largest text (layout, reach, plan), Hershey',
    6,
    () => buildWriting(PAPER, request(largest, 'hershey')),
  ],
];

const b = buildWriting(PAPER, request(largest, 'hershey'));
console.log(`largest text: ${largest.length} characters; load average before: ${load()}`);
console.log(
  b.ok
    ? `Hershey build: ${b.strokes.length} strokes, ${b.plan.durationS.toFixed(0)} s, ${b.plan.plan.setpoints.length} setpoints\n`
    : `Hershey build refused: ${b.message}\n`,
);
console.log(`| input | CPU time, median (ms) |${gc ? ' heap kept (MB) |' : ''}`);
console.log(`|---|---:|${gc ? '---:|' : ''}`);
for (const [what, runs, f] of cases) {
  const m = measure(runs, f);
  console.log(`| ${what} | ${m.ms.toFixed(m.ms < 1 ? 3 : 0)} |${gc ? ` ${m.heapMb!.toFixed(1)} |` : ''}`);
}
console.log(`\nload average after: ${load()}`);
