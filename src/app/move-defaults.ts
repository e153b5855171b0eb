/**
 * The Move panel's settings at start. A module of its own so that the page's first load, which
 * needs them, does not hold the planners (plan.ts), which run in a worker.
 */
import type { MoveSettings } from './plan';

export const DEFAULT_SETTINGS: MoveSettings = Object.freeze({
  profile: 'quintic',
  space: 'joint',
  duration: 2,
  lspbV: null,
  qd0: [0, 0, 0],
  qdf: [0, 0, 0],
  qdd0: [0, 0, 0],
  qddf: [0, 0, 0],
  periodS: 0.02,
} as MoveSettings);
