/**
 * The one way a refusal quotes what it was given: every message of src/program and src/settings
 * (program files, settings files, share links, the scripting API's steps) describes an untrusted
 * value with {@link describe}, so no message ever carries markup, a long string, or the text of a
 * hostile object.
 *
 * - A string is quoted only when it is at most 32 characters of letters, digits, spaces and
 *   . , _ + - : / ( ); otherwise it is described ("a 300-character string", "a string containing
 *   U+003C (less-than sign)"): markup characters are named, never written.
 * - A number is written as it reads (NaN, Infinity, -0 as 0); a list or an object is named by what
 *   it is ("a list of 3", "an object"), never walked, so a list nested 100,000 deep or an object
 *   that contains itself is described in constant time and stack.
 * - Describing never throws: a Proxy or a revoked Proxy whose traps throw is "a value that cannot
 *   be read".
 */

/** The most characters of a string ever quoted. */
export const MAX_QUOTED_CHARS = 32;

const SAFE_ECHO_CHAR = /[A-Za-z0-9 .,_+\-:/()]/;
const SAFE_ECHO = new RegExp(`^${SAFE_ECHO_CHAR.source}{0,${MAX_QUOTED_CHARS}}$`);

/** Describes an untrusted value for a message without ever quoting markup or a long string. */
export function describe(value: unknown): string {
  try {
    return describeOrThrow(value);
  } catch {
    // Array.isArray of a revoked Proxy, a length getter that throws, ...
    return 'a value that cannot be read';
  }
}

function describeOrThrow(value: unknown): string {
  if (value === null) return 'null';
  if (value === undefined) return 'nothing';
  if (typeof value === 'number') {
    if (Number.isNaN(value)) return 'NaN';
    if (!Number.isFinite(value)) return value > 0 ? 'Infinity' : '-Infinity';
    return Object.is(value, -0) ? '0' : String(value);
  }
  if (typeof value === 'boolean') return String(value);
  if (typeof value === 'string') {
    if (value === '') return 'an empty string';
    if (SAFE_ECHO.test(value)) return `"${value}"`;
    if (value.length > MAX_QUOTED_CHARS) return `a ${value.length}-character string`;
    const bad = firstDisallowedChar(value, SAFE_ECHO_CHAR);
    return bad ? `a string containing ${charName(bad)}` : 'a string';
  }
  if (Array.isArray(value)) {
    // A Proxy's length can be anything: only a whole number is told.
    const n: unknown = (value as unknown[]).length;
    return typeof n === 'number' && Number.isSafeInteger(n) ? `a list of ${n}` : 'a list';
  }
  if (typeof value === 'object') return 'an object';
  if (typeof value === 'function') return 'a function';
  return `a ${typeof value}`;
}

/** Is `s` short and harmless enough to be quoted as it is? */
export function isQuotable(s: string): boolean {
  return SAFE_ECHO.test(s) && s !== '';
}

/** The first character of `s` that does not match `allowed` (a one-character regexp), or null. */
export function firstDisallowedChar(s: string, allowed: RegExp): string | null {
  for (const ch of s) if (!allowed.test(ch)) return ch;
  return null;
}

/** Markup characters are named, never written, so no message can carry a tag. */
const MARKUP_NAMES: Record<string, string> = {
  '<': 'less-than sign',
  '>': 'greater-than sign',
  '&': 'ampersand',
  '"': 'quotation mark',
  "'": 'apostrophe',
  '`': 'grave accent',
  '\\': 'backslash',
};

/** "'#' (U+0023)", "U+003C (less-than sign)", or just "U+000A" for invisible characters. */
export function charName(ch: string): string {
  const code = ch.codePointAt(0) ?? 0;
  const hex = 'U+' + code.toString(16).toUpperCase().padStart(4, '0');
  const named = Object.prototype.hasOwnProperty.call(MARKUP_NAMES, ch) ? MARKUP_NAMES[ch] : undefined;
  if (named) return `${hex} (${named})`;
  const visible = code > 0x20 && code !== 0x7f && !(code >= 0x80 && code < 0xa0) && !/\p{M}|\p{Cf}/u.test(ch);
  return visible ? `'${ch}' (${hex})` : hex;
}
