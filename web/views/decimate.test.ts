import { describe, expect, it } from 'vitest';
import { minMaxColumns, simplifyPath } from './decimate';

/** A 300 s plan's sample times at 20 ms: 15,001 of them. */
const N = 15_001;
const T = Float64Array.from({ length: N }, (_, i) => i * 0.02);
/** A quintic rise 0 -> 90 with a ripple, and one sample's spike (what min/max must keep). */
const SPIKE = 7_777;
const signal = Array.from({ length: N }, (_, i) => {
  const s = i / (N - 1);
  const v = 90 * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5) + 3 * Math.sin(i / 7);
  return i === SPIKE ? v + 40 : v;
});
/** A velocity-like column that falls through zero, to check the order within a bucket. */
const falling = Array.from({ length: N }, (_, i) => Math.cos((Math.PI * i) / (N - 1)) * 50);

describe('minMaxColumns (plots drawn min/max per pixel column)', () => {
  const WIDTH = 600; // px of the plot; one bucket per pixel column
  const px = (t: number) => (t / T[N - 1]!) * WIDTH;
  const d = minMaxColumns(T, [signal, falling], WIDTH);

  it('draws two vertices per pixel column instead of 15,001 samples', () => {
    expect(d.t.length).toBe(2 * WIDTH);
    expect(d.cols[0]!.length).toBe(2 * WIDTH);
    expect(d.t[0]).toBe(0);
    expect(d.t[d.t.length - 1]).toBe(T[N - 1]);
  });

  it('keeps every extreme: the global min and max and a one-sample spike', () => {
    const drawn = d.cols[0]! as number[];
    expect(Math.max(...drawn)).toBe(Math.max(...signal));
    expect(Math.min(...drawn)).toBe(Math.min(...signal));
    expect(drawn).toContain(signal[SPIKE]);
  });

  it('is within 1 px of the full plot horizontally and exact vertically', () => {
    for (const [c, col] of [signal, falling].entries()) {
      const drawn = d.cols[c]! as number[];
      // Every sample's value is spanned by the drawn vertices within 1 px of it...
      for (let i = 0; i < N; i += 3) {
        const x = px(T[i]!);
        let lo = Infinity,
          hi = -Infinity;
        for (let k = 0; k < d.t.length; k++) {
          if (Math.abs(px(d.t[k]!) - x) > 1) continue;
          lo = Math.min(lo, drawn[k]!);
          hi = Math.max(hi, drawn[k]!);
        }
        expect(lo).toBeLessThanOrEqual(col[i]!);
        expect(hi).toBeGreaterThanOrEqual(col[i]!);
      }
      // ...and every drawn vertex is a sample's value, from a sample within 1 px of it.
      for (let k = 0; k < d.t.length; k++) {
        const x = px(d.t[k]!);
        const i0 = Math.max(0, Math.floor(((x - 1) / WIDTH) * (N - 1)));
        const i1 = Math.min(N - 1, Math.ceil(((x + 1) / WIDTH) * (N - 1)));
        expect(col.slice(i0, i1 + 1)).toContain(drawn[k]);
      }
    }
  });

  it('draws each column in the order its extremes occur (a fall is drawn falling)', () => {
    const drawn = d.cols[1]! as number[];
    for (let k = 0; k < WIDTH; k++) expect(drawn[2 * k]!).toBeGreaterThanOrEqual(drawn[2 * k + 1]!);
  });

  it('keeps gaps (null) and the values recorded so far of a followed trace', () => {
    const followed = new Array<number | null>(N).fill(null);
    for (let i = 0; i < 5_000; i += 2) followed[i] = signal[i]!;
    const f = minMaxColumns(T, [followed], WIDTH);
    const cols = f.cols[0]!;
    // Recorded up to sample 4,998 (pixel column 199): drawn there, a gap after.
    expect(cols.slice(0, 2 * 199).every((v) => v !== null)).toBe(true);
    expect(cols.slice(2 * 201).every((v) => v === null)).toBe(true);
  });

  it('returns a short plan as it is', () => {
    const s = minMaxColumns([0, 1, 2], [[1, null, 3]], 600);
    expect([...s.t]).toEqual([0, 1, 2]);
    expect(s.cols).toEqual([[1, null, 3]]);
  });
});

/** Distance from p to the segment ab. */
function segDist(p: { x: number; y: number }, a: { x: number; y: number }, b: { x: number; y: number }) {
  const dx = b.x - a.x,
    dy = b.y - a.y;
  const l2 = dx * dx + dy * dy;
  const u = l2 ? Math.max(0, Math.min(1, ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2)) : 0;
  return Math.hypot(p.x - a.x - u * dx, p.y - a.y - u * dy);
}

/** Points as the plan holds them: in columns. */
const cols = (pts: readonly { x: number; y: number }[]) => ({
  x: Float64Array.from(pts, (p) => p.x),
  y: Float64Array.from(pts, (p) => p.y),
});

describe('simplifyPath (the planned pen path at what the screen shows)', () => {
  // A 300 s joint move's pen path: a sweep of an arc with a small wobble, 15,001 points (cm).
  const path = Array.from({ length: N }, (_, i) => {
    const a = (i / (N - 1)) * 2.5;
    const r = 20 + 0.3 * Math.sin(a * 9);
    return { x: r * Math.cos(a), y: r * Math.sin(a) };
  });
  const TOL = 0.25 / 10; // a quarter pixel at the top view's 10 px/cm

  it('keeps both ends and draws far fewer points', () => {
    const s = simplifyPath(cols(path), TOL);
    expect(s[0]).toEqual(path[0]);
    expect(s[s.length - 1]).toEqual(path[N - 1]);
    expect(s.length).toBeLessThan(N / 5);
  });

  it('stays within the tolerance of the full path (each way)', () => {
    const s = simplifyPath(cols(path), TOL);
    const near = (p: { x: number; y: number }, line: readonly { x: number; y: number }[]) => {
      let m = Infinity;
      for (let k = 1; k < line.length; k++) m = Math.min(m, segDist(p, line[k - 1]!, line[k]!));
      return m;
    };
    for (let i = 0; i < N; i += 7) expect(near(path[i]!, s)).toBeLessThanOrEqual(TOL + 1e-12);
    // Every kept vertex is a vertex of the full path, so it lies on it.
    const keys = new Set(path.map((p) => `${p.x},${p.y}`));
    for (const p of s) expect(keys.has(`${p.x},${p.y}`)).toBe(true);
  });

  it('cuts a sharp corner by no more than the tolerance', () => {
    const corner = [
      ...Array.from({ length: 500 }, (_, i) => ({ x: i / 1000, y: 0 })),
      ...Array.from({ length: 500 }, (_, i) => ({ x: 0.5, y: i / 1000 })),
    ];
    const s = simplifyPath(cols(corner), TOL);
    let m = Infinity;
    for (let k = 1; k < s.length; k++) m = Math.min(m, segDist({ x: 0.5, y: 0 }, s[k - 1]!, s[k]!));
    expect(m).toBeLessThanOrEqual(TOL);
  });
});
