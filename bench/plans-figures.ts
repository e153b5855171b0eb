/**
 * Figures of issue 9 section 1 (plans the servos can follow): the issue's examples planned as the
 * page plans them, with what comes back (ok or the refusal), the duration, the peaks of the plan
 * against the MG995 limits (353 °/s, 1719 °/s²) and the time to plan. Uses only the planner and
 * the share-link reader, so the same script measures the code before and after.
 * `npx tsx bench/plans-figures.ts`.
 */
import { PAPER, deg } from '../src/arm';
import { DEFAULT_MOVE, planMove, type MoveRequest } from '../src/app/plan';
import { decodeShareFragment } from '../src/settings';

const R2D = 180 / Math.PI;
const goal = { x: 12, y: 10, phi: deg(90) };

function peaks(t: readonly number[], qd: readonly number[][], qdd: readonly number[][]) {
  let v = 0,
    a = 0,
    dv = 0,
    bad = 0;
  for (let k = 0; k < t.length; k++)
    for (let j = 0; j < 3; j++) {
      const x = qd[k]![j]!,
        y = qdd[k]![j]!;
      if (!Number.isFinite(x) || !Number.isFinite(y)) bad++;
      else {
        v = Math.max(v, Math.abs(x));
        a = Math.max(a, Math.abs(y));
        if (k > 0) dv = Math.max(dv, Math.abs(x - qd[k - 1]![j]!));
      }
    }
  return { v: v * R2D, a: a * R2D, dv: dv * R2D, bad };
}

function row(label: string, s: Partial<MoveRequest>): void {
  const settings = { ...DEFAULT_MOVE, ...s } as MoveRequest;
  const t0 = performance.now();
  const r = planMove(PAPER, PAPER.home, goal, 'nearest', settings);
  const ms = performance.now() - t0;
  if (!r.ok) {
    console.log(`| ${label} | refused: ${r.message} | | | | ${ms.toFixed(1)} ms |`);
    return;
  }
  const tr = r.move.traj;
  const p = peaks(tr.t, tr.qd, tr.qdd);
  console.log(
    `| ${label} | ok, ${+r.move.duration.toFixed(3)} s, ${tr.t.length} samples | ${p.v.toFixed(0)} °/s | ` +
      `${p.a.toFixed(0)} °/s² | ${p.dv.toFixed(0)} °/s${p.bad ? `; ${p.bad} values NaN/Infinity` : ''} | ${ms.toFixed(1)} ms |`,
  );
}

console.log(
  '| home -> (12, 10, 90°) | result | peak speed | peak accel | largest speed step between samples | plan time |',
);
console.log('|---|---|---:|---:|---:|---:|');
row('quintic, joint, 0.2 s', { profile: 'quintic', duration: 0.2 });
row('quintic, Cartesian, 0.3 s', { profile: 'quintic', space: 'cartesian', duration: 0.3 });
row('LSPB, Cartesian, 2 s', { profile: 'lspb', space: 'cartesian', duration: 2 });
for (const profile of ['cubic', 'quintic', 'lspb'] as const)
  row(`${profile}, Cartesian, as fast as the servos allow`, {
    profile,
    space: 'cartesian',
    duration: 'auto',
  });
row('quintic, joint, as fast as the servos allow', { profile: 'quintic', duration: 'auto' });
row('quintic, joint, 0.001 s', { profile: 'quintic', duration: 0.001 });
row('LSPB, joint, 1e-300 s', { profile: 'lspb', duration: 1e-300 });
row('cubic, joint, 1e-300 s', { profile: 'cubic', duration: 1e-300 });
row('quintic, Cartesian, 3600 s', { profile: 'quintic', space: 'cartesian', duration: 3600 });

console.log('\n| share link | decoded |');
console.log('|---|---|');
for (const link of [
  '#v=1&to=12,10,90&T=0.001',
  '#v=1&to=12,10,90&profile=lspb&T=1e-300',
  '#v=1&to=12,10,90&profile=cubic&T=1e-300',
  '#v=1&to=12,10,90&T=3600&space=cartesian',
]) {
  const r = decodeShareFragment(link);
  const m = r.kind === 'ok' ? r.settings.move : null;
  console.log(
    `| \`${link}\` | ${r.kind === 'error' ? `refused: ${r.errors.join('; ')}` : `ok: T = ${m?.duration}, ${m?.space}`} |`,
  );
}
