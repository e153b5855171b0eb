/**
 * A program in the share link: the `prog` parameter is the program's JSON (compact, the same
 * versioned schema as a program file) as UTF-8 in base64url (RFC 4648 section 5: A-Z a-z 0-9 - _,
 * no padding), so it needs no escaping in a URL and cannot break the link's `&`/`=` structure.
 * Base64 grows the JSON by a third; escaping JSON's quotes and braces for a URL would double it.
 *
 * Reading is bounded before any work: at most MAX_SHARE_PROGRAM_CHARS characters, only the
 * base64url alphabet, UTF-8 that decodes without a replacement character; then the program is
 * checked by parseProgram like a file (the step, the field and why when it is refused).
 */
import { parseProgram } from '../program/validate';
import type { Program } from '../program/types';

/** Longest `prog` value: 8000 base64url characters, 6000 bytes of JSON (about 100 short steps). */
export const MAX_SHARE_PROGRAM_CHARS = 8000;

const BASE64URL = /^[A-Za-z0-9_-]*$/;

function toBase64Url(bytes: Uint8Array): string {
  let binary = '';
  for (const b of bytes) binary += String.fromCharCode(b);
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text: string): Uint8Array | null {
  // A length of 1 mod 4 is never the end of a base64 text (6 bits do not make a byte).
  if (text.length % 4 === 1) return null;
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/');
  const binary = atob(b64 + '='.repeat((4 - (b64.length % 4)) % 4));
  return Uint8Array.from(binary, (c) => c.charCodeAt(0));
}

/** The `prog` value of a program, or null when it is longer than a link may carry. */
export function encodeShareProgram(p: Program): string | null {
  const text = toBase64Url(new TextEncoder().encode(JSON.stringify(p)));
  return text.length <= MAX_SHARE_PROGRAM_CHARS ? text : null;
}

/** How long the `prog` value of a program would be, characters (for the page's message). */
export function shareProgramChars(p: Program): number {
  return Math.ceil((new TextEncoder().encode(JSON.stringify(p)).length * 4) / 3);
}

/** Reads a `prog` value. Never throws: a refusal says what was wrong. */
export function decodeShareProgram(
  text: string,
): { readonly ok: true; readonly program: Program } | { readonly ok: false; readonly message: string } {
  const refuse = (why: string) => ({ ok: false as const, message: `"prog" (the program) ${why}` });
  if (text.length > MAX_SHARE_PROGRAM_CHARS)
    return refuse(`is ${text.length} characters long; at most ${MAX_SHARE_PROGRAM_CHARS} are accepted`);
  if (!BASE64URL.test(text))
    return refuse('must be base64url text (letters, digits, - and _), as the page writes it');
  const bytes = fromBase64Url(text);
  if (!bytes) return refuse('is cut short: its base64url text does not end on a whole byte');
  let json: string;
  try {
    json = new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    return refuse('is not UTF-8 text');
  }
  const r = parseProgram(json);
  return r.ok ? r : refuse(`was refused: ${r.message}`);
}
