/** What the benchmark scripts print: a time per call, in the unit that fits it. */

/** `ns` as "123 ns", "1.23 µs" or "1.234 ms"; `digits` decimals in µs, one more in ms. */
export function formatNs(ns: number, digits = 2): string {
  if (ns >= 1e6) return `${(ns / 1e6).toFixed(digits + 1)} ms`;
  if (ns >= 1e3) return `${(ns / 1e3).toFixed(digits)} µs`;
  return `${ns.toFixed(0)} ns`;
}
