/** One benchmark: a name, the target it must meet (ns per op), and the work of one op. */
export interface BenchCase {
  readonly name: string;
  /** The figure it must reach, in nanoseconds per operation (null: no target, just measured). */
  readonly targetNs: number | null;
  /**
   * Operations per timed call: small operations are run this many times in a loop per sample so
   * that the timer's own cost (tens of ns) does not swamp them. Default 1.
   */
  readonly batch?: number;
  /** Prepares inputs once, returns the function timed per operation. */
  readonly setup: () => () => unknown;
}
