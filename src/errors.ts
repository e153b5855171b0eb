/**
 * Errors shared by the whole library.
 *
 * Every library function that is given bad input (NaN, a wrong array length, a negative length, an
 * unsorted time vector, ...) throws an {@link InputError} whose message says what was wrong and what
 * is allowed, e.g. "links[2] must be a positive finite length in cm, got -1".
 */
export class InputError extends Error {
  /** The offending field or argument, as a path ("links[2]", "pose.phi", "t"), when known. */
  readonly field?: string;
  /** Every problem found, when validation collected several (message joins them with "; "). */
  readonly errors: readonly string[];

  constructor(message: string | readonly string[], field?: string) {
    const list = typeof message === 'string' ? [message] : message;
    super(list.join('; '));
    this.name = 'InputError';
    this.errors = list;
    if (field !== undefined) this.field = field;
  }
}

/** Formats a value received as input for an error message: numbers as written, others as JSON. */
export function describeValue(value: unknown): string {
  if (typeof value === 'number') return Object.is(value, -0) ? '0' : String(value);
  if (value === undefined) return 'undefined';
  if (typeof value === 'function') return 'a function';
  if (typeof value === 'bigint') return `${value}n`;
  try {
    const json = JSON.stringify(value);
    if (json === undefined) return String(value);
    return json.length > 60 ? json.slice(0, 57) + '...' : json;
  } catch {
    return String(value);
  }
}
