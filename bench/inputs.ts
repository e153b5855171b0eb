/** Inputs more than one benchmark times, so their figures compare. */

/** Five joint-space vias (rad) from home and back: the via-path benchmarks' path. */
export const VIAS: readonly (readonly number[])[] = [
  [0, 0, 0],
  [1, -0.5, 0.5],
  [1.5, -1, 1],
  [0.5, -1.5, 0.2],
  [0, 0, 0],
];
