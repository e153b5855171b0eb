/**
 * The region the pen can reach for a fixed orientation phi, sampled on a grid, for the 2D view to
 * shade (recomputed when phi changes: about a millisecond at 0.5 cm).
 */
import type { Chain } from '../arm/model';
import { InputError, describeValue } from '../errors';
import { IkBranches, branchesOf, SINGULAR_TOL } from './branches';
import { chainParams } from './params';

export interface WorkspaceOptions {
  /** Grid spacing in cm (default 0.5; allowed 0.05 .. 10). */
  readonly resolutionCm?: number;
}

export interface WorkspaceGrid {
  readonly phi: number;
  readonly resolutionCm: number;
  /** Grid columns (x) and rows (y). */
  readonly nx: number;
  readonly ny: number;
  /** x of each column and y of each row, cm; symmetric about 0 (0 is a grid line), covering the full reach. */
  readonly xs: Float64Array;
  readonly ys: Float64Array;
  /**
   * 1 where the pen can be at (xs[i], ys[j]) with orientation phi with every joint within its
   * limits (some IK solution withinLimits), else 0. Row-major: index j * nx + i.
   */
  readonly reachable: Uint8Array;
  /** 1 where the pose is geometrically reachable, limits ignored (same layout). */
  readonly geometric: Uint8Array;
  /** Number of cells set in `reachable`. */
  readonly count: number;
}

/**
 * Samples the pen's workspace at orientation `phi` (rad): runs the closed-form IK (both branches,
 * limits checked, no allocation) at every grid point of the square of half-side a1 + a2 + a3.
 * @throws InputError on a non-finite phi, a resolution out of range, or an invalid chain.
 */
export function sampleWorkspace(chain: Chain, phi: number, options: WorkspaceOptions = {}): WorkspaceGrid {
  const p = chainParams(chain);
  if (!Number.isFinite(phi))
    throw new InputError(`phi must be a finite angle in radians, got ${describeValue(phi)}`, 'phi');
  const res = options.resolutionCm ?? 0.5;
  if (!(typeof res === 'number' && res >= 0.05 && res <= 10)) {
    throw new InputError(
      `resolutionCm must be a grid spacing in cm from 0.05 to 10, got ${describeValue(res)}`,
      'resolutionCm',
    );
  }
  const reach = p[0]! + p[1]! + p[2]!;
  const half = Math.ceil(reach / res);
  const n = 2 * half + 1;
  const xs = new Float64Array(n);
  for (let i = 0; i < n; i++) xs[i] = (i - half) * res;
  const ys = xs.slice();
  const reachable = new Uint8Array(n * n);
  const geometric = new Uint8Array(n * n);
  const b = new IkBranches();
  let count = 0;
  for (let j = 0; j < n; j++) {
    const y = ys[j]!;
    const row = j * n;
    for (let i = 0; i < n; i++) {
      branchesOf(p, xs[i]!, y, phi, undefined, SINGULAR_TOL, b, false);
      if (b.count === 0) continue;
      geometric[row + i] = 1;
      if (b.upOk || b.downOk) {
        reachable[row + i] = 1;
        count++;
      }
    }
  }
  return { phi, resolutionCm: res, nx: n, ny: n, xs, ys, reachable, geometric, count };
}
