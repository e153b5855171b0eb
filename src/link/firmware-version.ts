/**
 * The version handshake (issue 11, section 2): on connect, the board's banner is compared with
 * the firmware image the page ships, so a classroom's boards and a hosted page cannot drift apart
 * unnoticed.
 *
 * The page's version is read from the image itself: the firmware prints its banner from one
 * string in flash (`report.cpp`'s BANNER: `Arm3R <version> proto:<p> caps:...`, built from
 * config.h's ARM3R_VERSION and ARM3R_PROTOCOL), so the bytes Install would write are the only
 * source, and a second copy of the number cannot go stale.
 *
 * Versions are dotted decimal numbers compared field by field (0.1.0 < 0.1.10 < 0.2); anything
 * else after them (a pre-release tag) makes a version not comparable and is said so, never
 * guessed.
 */
import { FIRMWARE_NAME, parseBanner, PROTOCOL_VERSION, type Banner } from '../protocol';

/** What a firmware says it is: name, version, protocol. */
export interface FirmwareId {
  readonly name: string;
  readonly version: string;
  readonly protocol: number;
}

/** The longest banner we read out of an image (the real one is about 120 characters). */
const BANNER_MAX = 256;

/**
 * The banner string inside a firmware image (its flash bytes), or null when there is none (a
 * student's own program). One pass over the image for the name, then at most BANNER_MAX bytes.
 */
export function imageFirmware(image: Uint8Array): FirmwareId | null {
  const head = Array.from(`${FIRMWARE_NAME} `, (c) => c.charCodeAt(0));
  outer: for (let i = 0; i + head.length <= image.length; i++) {
    for (let k = 0; k < head.length; k++) if (image[i + k] !== head[k]) continue outer;
    let text = '';
    for (let j = i; j < image.length && j - i < BANNER_MAX; j++) {
      const b = image[j]!;
      if (b === 0) break;
      if (b < 0x20 || b > 0x7e) {
        text = '';
        break;
      }
      text += String.fromCharCode(b);
    }
    const b = text ? parseBanner(text) : null;
    if (b) return { name: b.name, version: b.version, protocol: b.protocol };
  }
  return null;
}

const DOTTED = /^\d{1,9}(\.\d{1,9}){0,3}$/;

/** -1, 0 or 1 as version a is older, the same or newer than b; null when either is not dotted numbers. */
export function compareVersions(a: string, b: string): -1 | 0 | 1 | null {
  if (!DOTTED.test(a) || !DOTTED.test(b)) return null;
  const x = a.split('.').map(Number);
  const y = b.split('.').map(Number);
  for (let i = 0; i < Math.max(x.length, y.length); i++) {
    const d = (x[i] ?? 0) - (y[i] ?? 0);
    if (d !== 0) return d < 0 ? -1 : 1;
  }
  return 0;
}

/**
 * The outcome of connecting, against what the page ships:
 * - `same`: go on;
 * - `older`: the board's firmware (or protocol) is older: say so and offer Update (`usable`: the
 *   protocol is the same, so the page can still drive it);
 * - `newer`: the board's is newer than the page's: say the page is older (`usable` as above);
 * - `unknown`: a version that cannot be compared (a student's own build, or the page could not
 *   read its own image): said as it is;
 * - `none`: no banner (another sketch, an empty board): offer Install; `heard` is what came.
 */
export type Handshake =
  | { readonly kind: 'same'; readonly board: FirmwareId }
  | {
      readonly kind: 'older' | 'newer';
      readonly board: FirmwareId;
      readonly page: FirmwareId;
      readonly usable: boolean;
    }
  | {
      readonly kind: 'unknown';
      readonly board: FirmwareId;
      /** Null when the page could not read its own image. */
      readonly page: FirmwareId | null;
      readonly usable: boolean;
    }
  | { readonly kind: 'none'; readonly heard: readonly string[] };

/** Compares the board's banner with the page's image (null: the page could not read its image). */
export function handshake(board: FirmwareId | Banner, page: FirmwareId | null): Handshake {
  const id: FirmwareId = { name: board.name, version: board.version, protocol: board.protocol };
  const usable = id.protocol === PROTOCOL_VERSION;
  if (!page) return { kind: 'unknown', board: id, page: null, usable };
  const v = compareVersions(id.version, page.version);
  const order = id.protocol !== page.protocol ? Math.sign(id.protocol - page.protocol) : v;
  if (order === 0) return { kind: 'same', board: id };
  if (order === null) return { kind: 'unknown', board: id, page, usable };
  return { kind: order < 0 ? 'older' : 'newer', board: id, page, usable };
}

/** What the page says about a handshake, in plain words (null for `same`: nothing to say). */
export function describeHandshake(h: Handshake): string | null {
  const name = (f: FirmwareId) => `${f.name} ${f.version} (protocol ${f.protocol})`;
  switch (h.kind) {
    case 'same':
      return null;
    case 'older':
      return (
        `The board runs ${name(h.board)}, older than this page’s ${name(h.page)}. ` +
        (h.usable
          ? 'It works, but update it to get what is new: Update installs this page’s firmware (about 10 s).'
          : 'This page cannot talk to it: Update installs this page’s firmware (about 10 s).')
      );
    case 'newer':
      return (
        `The board runs ${name(h.board)}, newer than this page’s ${name(h.page)}: this page is older than the board’s firmware. ` +
        (h.usable
          ? 'It works, but open the newer Arm3R page to use everything the board can do.'
          : 'This page cannot talk to it: open the Arm3R page that came with that firmware (or Install this page’s older one).')
      );
    case 'unknown':
      return (
        `The board runs ${name(h.board)}; ` +
        (h.page
          ? `this page ships ${name(h.page)}, and the two versions cannot be compared (a build of your own?). `
          : 'this page could not read its own firmware image to compare (reload the page). ') +
        (h.usable
          ? 'The protocol is the same, so it works.'
          : 'This page cannot talk to it: Install puts this page’s firmware on it.')
      );
    case 'none': {
      const heard = [...new Set(h.heard.map((l) => l.trim()).filter(Boolean))].slice(0, 2);
      return (
        'The board did not announce itself as Arm3R: ' +
        (heard.length
          ? `it sent “${heard.join(' / ').slice(0, 80)}” (another program, or another baud rate than 115200)`
          : 'nothing came from it (an empty board, or one running a silent program)') +
        '. If it is an Arduino Mega 2560, Install Arm3R firmware puts the firmware on it (about 10 s; the bootloader stays).'
      );
    }
  }
}
