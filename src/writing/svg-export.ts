/**
 * SVG export: what was drawn (strokes in cm, y up) as an SVG document in cm, one <polyline> per
 * stroke. Pure string work, no DOM.
 */
import { boundsOf, type Stroke } from './geometry';

export interface SvgExportOptions {
  /** Pen line width, mm (default 0.5). */
  readonly penWidthMm?: number;
  /** Margin round the drawing, cm (default 0.5). */
  readonly marginCm?: number;
  /** Pen-up moves to draw dashed (from the end of one stroke to the start of the next); default none. */
  readonly travel?: boolean;
  /** A title element (escaped). */
  readonly title?: string;
}

const n4 = (v: number) => {
  const r = Math.round(v * 1e4) / 1e4;
  return Object.is(r, -0) ? '0' : String(r);
};

function escapeXml(s: string): string {
  return s.replace(
    /[<>&"']/g,
    (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;', "'": '&apos;' })[c]!,
  );
}

/**
 * The strokes (cm, y up) as an SVG document in cm: one <polyline> per stroke (a dot is a
 * zero-length <line> with a round cap), y flipped so the drawing reads as on the paper, sized to
 * the strokes' bounds plus the margin.
 */
export function toSvg(strokes: readonly Stroke[], options: SvgExportOptions = {}): string {
  const pen = (options.penWidthMm ?? 0.5) / 10;
  const m = options.marginCm ?? 0.5;
  const b = boundsOf(strokes) ?? { minX: 0, minY: 0, maxX: 0, maxY: 0 };
  const w = b.maxX - b.minX + 2 * m,
    h = b.maxY - b.minY + 2 * m;
  const X = (x: number) => n4(x - b.minX + m);
  const Y = (y: number) => n4(b.maxY - y + m);
  const out: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${n4(w)}cm" height="${n4(h)}cm" viewBox="0 0 ${n4(w)} ${n4(h)}">`,
  ];
  if (options.title) out.push(`  <title>${escapeXml(options.title)}</title>`);
  out.push(
    `  <g fill="none" stroke="#000" stroke-width="${n4(pen)}" stroke-linecap="round" stroke-linejoin="round">`,
  );
  for (const s of strokes) {
    const p = s.points;
    if (p.length === 1)
      out.push(`    <line x1="${X(p[0]![0])}" y1="${Y(p[0]![1])}" x2="${X(p[0]![0])}" y2="${Y(p[0]![1])}"/>`);
    else out.push(`    <polyline points="${p.map(([x, y]) => `${X(x)},${Y(y)}`).join(' ')}"/>`);
  }
  out.push('  </g>');
  if (options.travel && strokes.length > 1) {
    out.push(
      `  <g fill="none" stroke="#888" stroke-width="${n4(pen / 2)}" stroke-dasharray="${n4(pen * 3)} ${n4(pen * 3)}">`,
    );
    for (let i = 1; i < strokes.length; i++) {
      const a = strokes[i - 1]!.points.at(-1)!,
        c = strokes[i]!.points[0]!;
      out.push(`    <line x1="${X(a[0])}" y1="${Y(a[1])}" x2="${X(c[0])}" y2="${Y(c[1])}"/>`);
    }
    out.push('  </g>');
  }
  out.push('</svg>');
  return out.join('\n') + '\n';
}
