/**
 * Input bounds (issue 9, section 2): what hostile or oversized input costs. Each 1 MB hostile SVG
 * is parsed or refused within 100 ms; the 100,000-point path (about 520 kB) is imported, fitted,
 * simplified and planned, and 100,000 random points or a 10 km stroke refused, within 200 ms.
 * `npx tsx bench/run.ts bounds:`.
 */
import type { BenchCase } from './case';
import { PAPER } from '../src/arm/index';
import { parseReply, withCrc } from '../src/protocol/index';
import { DEFAULT_AREA, fitStrokes, parseSvg, planWriting, type Point } from '../src/writing/index';
import { densePathSvg, hostileSvgs } from '../test-support/writing/hostile';

/** parseSvg's result or its refusal, whichever: the cost is what is measured. */
function importOrRefuse(svg: string): unknown {
  try {
    return parseSvg(svg);
  } catch (e) {
    return e;
  }
}

function plan(strokes: { points: Point[] }[]): unknown {
  const p = planWriting(PAPER, strokes);
  return p.ok ? p.durationS : p.message;
}

let reported = false;
function report(): void {
  if (reported) return;
  reported = true;
  const strokes = fitStrokes(parseSvg(densePathSvg(100_000)), DEFAULT_AREA);
  const p = planWriting(PAPER, strokes);
  if (!p.ok) throw new Error(p.message);
  console.log(
    `the 100,000-point path fitted to the default area: a ${p.durationS.toFixed(2)} s job, ` +
      `${p.inkCm.toFixed(1)} cm of ink, ${p.plan.setpoints.length} setpoints, pen within ` +
      `${(p.maxDeviationCm * 10).toFixed(3)} mm of the 100,000-point stroke`,
  );
}

export const cases: BenchCase[] = [
  ...hostileSvgs().map((c): BenchCase => ({
    name: `bounds: 1 MB SVG, ${c.name} (${c.refused ? 'refused' : 'imported'})`,
    targetNs: 100e6,
    setup: () => () => importOrRefuse(c.svg),
  })),
  {
    name: 'bounds: 100,000-point SVG path imported, fitted, simplified and planned',
    targetNs: 200e6,
    setup: () => {
      report();
      const svg = densePathSvg(100_000);
      return () => plan(fitStrokes(parseSvg(svg), DEFAULT_AREA) as { points: Point[] }[]);
    },
  },
  {
    name: 'bounds: 100,000 random points in the area refused (ink)',
    targetNs: 200e6,
    setup: () => {
      let seed = 7;
      const rnd = () => (seed = (seed * 16807) % 2147483647) / 2147483647;
      const pts = Array.from({ length: 100_000 }, () => [-8 + 16 * rnd(), 15 + 4 * rnd()] as Point);
      return () => plan([{ points: pts }]);
    },
  },
  {
    name: 'bounds: one 10 km stroke refused (ink)',
    targetNs: 200e6,
    setup: () => () =>
      plan([
        {
          points: [
            [0, 17],
            [1e6, 17],
          ],
        },
      ]),
  },
  {
    name: 'bounds: parseReply of a status with a 400-digit field (unknown)',
    targetNs: null,
    batch: 100,
    setup: () => {
      const line = withCrc(`<Idle|C:0,0,0|F:0,0,-${'9'.repeat(400)}|P:0|Q:32|R:128|N:1|E:1|A:0>`);
      return () => parseReply(line);
    },
  },
];
