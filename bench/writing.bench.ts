/**
 * Writing benchmarks (issue 6, section 6): planning a 10-character line (layout, reach check with
 * the phi search, tool path to a MotionPlan) <= 20 ms; and, printed before the table, the writing
 * time of "0123456789" at the default size and the servo limits. `npx tsx bench/run.ts writ`.
 */
import type { BenchCase } from './case';
import { PAPER } from '../src/arm/index';
import {
  DEFAULT_AREA,
  DEFAULT_STYLE,
  checkReach,
  layoutText,
  planWriting,
  toSvg,
} from '../src/writing/index';

const LINE = '0123456789';

function report(): void {
  const strokes = layoutText(LINE, DEFAULT_AREA, DEFAULT_STYLE).strokes;
  for (const corners of ['blend', 'stop'] as const) {
    const p = planWriting(PAPER, strokes, { corners });
    if (!p.ok) throw new Error(p.message);
    console.log(
      `writing "${LINE}" (PAPER arm, ${DEFAULT_STYLE.charHeight} cm letters at (${DEFAULT_AREA.x}, ${DEFAULT_AREA.y}) cm, ` +
        `corners ${corners}): ${p.durationS.toFixed(2)} s in all = ${p.drawS.toFixed(2)} s drawing + ` +
        `${p.travelS.toFixed(2)} s pen-up travel + lifts/drops/dwells; ${p.strokes.length} strokes, ` +
        `${p.inkCm.toFixed(1)} cm of ink, ${p.plan.setpoints.length} setpoints at ${p.plan.periodS * 1000} ms, ` +
        `max model deviation ${(p.maxDeviationCm * 10).toFixed(3)} mm, phi ${((p.phi * 180) / Math.PI).toFixed(1)} deg`,
    );
  }
}

let reported = false;

export const cases: BenchCase[] = [
  {
    name: 'writing: plan a 10-character line (layout + reach + tool path, "0123456789")',
    targetNs: 20e6,
    setup: () => {
      if (!reported) {
        report();
        reported = true;
      }
      return () => {
        const L = layoutText(LINE, DEFAULT_AREA, DEFAULT_STYLE);
        return planWriting(PAPER, L.strokes);
      };
    },
  },
  {
    name: 'writing: plan a 10-character line, corners stopped',
    targetNs: 20e6,
    setup: () => () =>
      planWriting(PAPER, layoutText(LINE, DEFAULT_AREA, DEFAULT_STYLE).strokes, { corners: 'stop' }),
  },
  {
    name: 'writing: layout of 10 characters',
    targetNs: null,
    setup: () => () => layoutText(LINE, DEFAULT_AREA, DEFAULT_STYLE),
  },
  {
    name: 'writing: reach check of 10 characters with the phi search',
    targetNs: null,
    setup: () => {
      const s = layoutText(LINE, DEFAULT_AREA, DEFAULT_STYLE).strokes;
      return () => checkReach(PAPER, s);
    },
  },
  {
    name: 'writing: SVG export of 10 characters',
    targetNs: null,
    setup: () => {
      const s = layoutText(LINE, DEFAULT_AREA, DEFAULT_STYLE).strokes;
      return () => toSvg(s);
    },
  },
];
