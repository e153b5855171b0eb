/**
 * A linear scanner for the XML of an SVG file: finds the tags (with their attributes), skips
 * comments and processing instructions, and refuses what could be hostile (DOCTYPE and ENTITY
 * declarations, CDATA sections, malformed or unclosed markup) with a message.
 *
 * Linear time: the text is read left to right with indexOf and a cursor that never moves back.
 * Every indexOf either finds its target (and the cursor moves past it) or fails (and the scan
 * stops with an error), so each character is examined a bounded number of times whatever the
 * input ("<a<a<a...", "<!--<!--...", "<?<?..." all stop at their first malformed item).
 * No regular expression is used, so no backtracking can make a crafted input expensive.
 */
import { InputError, describeValue } from '../errors';

export interface SvgTag {
  /** The element name as written (a leading "svg:" prefix kept). */
  readonly raw: string;
  /** The element name without a leading "svg:" prefix. */
  readonly name: string;
  /** `</name>` */
  readonly closing: boolean;
  /** `<name ... />` */
  readonly selfClosing: boolean;
  /** Attribute values with the five XML entities and character references decoded. */
  readonly attrs: ReadonlyMap<string, string>;
  /** Where the tag starts in the text (for messages). */
  readonly at: number;
}

/** @throws InputError with "SVG import: " and the message, naming the field 'svg'. */
export function svgFail(msg: string): never {
  throw new InputError(`SVG import: ${msg}`, 'svg');
}

const near = (text: string, at: number) => describeValue(text.slice(at, at + 30));

const isSpace = (c: number) => c === 0x20 || c === 0x09 || c === 0x0a || c === 0x0d;
/** XML name characters we accept: ASCII letters, digits, '_', ':', '.', '-' (no leading digit, '.', '-'). */
const isNameStart = (c: number) =>
  (c >= 0x41 && c <= 0x5a) || (c >= 0x61 && c <= 0x7a) || c === 0x5f || c === 0x3a;
const isNameChar = (c: number) => isNameStart(c) || (c >= 0x30 && c <= 0x39) || c === 0x2e || c === 0x2d;

const isDigit = (c: number) => c >= 0x30 && c <= 0x39;
const isHex = (c: number) => isDigit(c) || (c >= 0x41 && c <= 0x46) || (c >= 0x61 && c <= 0x66);
function allDigits(s: string, hex: boolean): boolean {
  for (let i = 0; i < s.length; i++) if (!(hex ? isHex : isDigit)(s.charCodeAt(i))) return false;
  return true;
}

const NAMED: Readonly<Record<string, string>> = { amp: '&', lt: '<', gt: '>', quot: '"', apos: "'" };

/**
 * Decodes the five predefined XML entities and numeric character references (&#60; &#x3c;).
 * Any other `&name;` is refused: without a DOCTYPE there are no other entities, and ours never
 * expand (no "billion laughs"). One pass: each '&' looks at most 10 characters ahead.
 */
export function decodeEntities(s: string): string {
  let amp = s.indexOf('&');
  if (amp < 0) return s;
  const out: string[] = [];
  let from = 0;
  while (amp >= 0) {
    const semi = s.indexOf(';', amp);
    if (semi < 0 || semi - amp > 10) svgFail(`an '&' in an attribute is not an entity: near ${near(s, amp)}`);
    const e = s.slice(amp + 1, semi);
    let ch: string | undefined;
    if (e[0] === '#') {
      const hex = e[1] === 'x' || e[1] === 'X';
      const digits = e.slice(hex ? 2 : 1);
      const cp = digits.length > 0 && allDigits(digits, hex) ? parseInt(digits, hex ? 16 : 10) : NaN;
      if (cp > 0 && cp <= 0x10ffff) ch = String.fromCodePoint(cp);
    } else ch = NAMED[e];
    if (ch === undefined)
      svgFail(
        `the entity &${e}; is not allowed (only &amp; &lt; &gt; &quot; &apos; and character references)`,
      );
    out.push(s.slice(from, amp), ch);
    from = semi + 1;
    amp = s.indexOf('&', from);
  }
  out.push(s.slice(from));
  return out.join('');
}

/**
 * Reads the attributes of a tag from `pos` (just after its name) to its '>' and returns them
 * with the position after the '>' and whether the tag closed itself ("/>").
 */
function readAttributes(
  text: string,
  pos: number,
  tag: string,
): { attrs: Map<string, string>; end: number; selfClosing: boolean } {
  const attrs = new Map<string, string>();
  const n = text.length;
  for (;;) {
    const before = pos;
    while (pos < n && isSpace(text.charCodeAt(pos))) pos++;
    if (pos >= n) svgFail(`<${tag}> is not closed with '>'`);
    const c = text.charCodeAt(pos);
    if (c === 0x3e /* > */) return { attrs, end: pos + 1, selfClosing: false };
    if (c === 0x2f /* / */) {
      if (text.charCodeAt(pos + 1) !== 0x3e) svgFail(`<${tag}> has a stray '/' near ${near(text, pos)}`);
      return { attrs, end: pos + 2, selfClosing: true };
    }
    if (!isNameStart(c) || pos === before)
      svgFail(`<${tag}> is malformed near ${near(text, pos)} (expected an attribute, '>' or '/>')`);
    const nameStart = pos;
    while (pos < n && isNameChar(text.charCodeAt(pos))) pos++;
    const name = text.slice(nameStart, pos);
    while (pos < n && isSpace(text.charCodeAt(pos))) pos++;
    if (text.charCodeAt(pos) !== 0x3d /* = */)
      svgFail(`<${tag}> attribute ${name} has no value (write ${name}="...")`);
    pos++;
    while (pos < n && isSpace(text.charCodeAt(pos))) pos++;
    const q = text.charCodeAt(pos);
    if (q !== 0x22 && q !== 0x27)
      svgFail(`<${tag}> attribute ${name} must be quoted, near ${near(text, pos)}`);
    const close = text.indexOf(q === 0x22 ? '"' : "'", pos + 1);
    if (close < 0) svgFail(`<${tag}> attribute ${name} has no closing quote`);
    const raw = text.slice(pos + 1, close);
    if (raw.includes('<')) svgFail(`<${tag}> attribute ${name} contains '<' (write &lt;)`);
    if (attrs.has(name)) svgFail(`<${tag}> has the attribute ${name} twice`);
    attrs.set(name, decodeEntities(raw));
    pos = close + 1;
  }
}

/**
 * Calls `visit` for every tag of the document, in order. Text between tags is ignored (it draws
 * nothing); comments and processing instructions (`<?xml ...?>`) are skipped; anything else
 * starting with `<!` is refused.
 * @throws InputError (via svgFail) at the first malformed or forbidden item, saying what and where.
 */
export function scanTags(text: string, visit: (tag: SvgTag) => void): void {
  let pos = 0;
  for (;;) {
    const lt = text.indexOf('<', pos);
    if (lt < 0) return;
    if (text.startsWith('<!--', lt)) {
      const end = text.indexOf('-->', lt + 4);
      if (end < 0) svgFail('a comment is not closed (no -->)');
      pos = end + 3;
      continue;
    }
    if (text.startsWith('<?', lt)) {
      const end = text.indexOf('?>', lt + 2);
      if (end < 0) svgFail('a processing instruction (<?...) is not closed (no ?>)');
      pos = end + 2;
      continue;
    }
    if (text.startsWith('<![CDATA[', lt)) svgFail('CDATA sections are not allowed');
    if (text.startsWith('<!', lt)) {
      const word = text.slice(lt + 2, lt + 9).toUpperCase();
      if (word.startsWith('DOCTYPE') || word.startsWith('ENTITY'))
        svgFail('DOCTYPE and ENTITY declarations are not allowed (they can expand without bound)');
      svgFail(`markup declarations (<!...) are not allowed, found ${near(text, lt)}`);
    }
    const closing = text.charCodeAt(lt + 1) === 0x2f;
    let p = closing ? lt + 2 : lt + 1;
    if (!isNameStart(text.charCodeAt(p))) svgFail(`a tag is malformed near ${near(text, lt)}`);
    const nameStart = p;
    while (p < text.length && isNameChar(text.charCodeAt(p))) p++;
    const raw = text.slice(nameStart, p);
    const name = raw.startsWith('svg:') ? raw.slice(4) : raw;
    if (closing) {
      while (p < text.length && isSpace(text.charCodeAt(p))) p++;
      if (text.charCodeAt(p) !== 0x3e) svgFail(`</${raw}> is malformed near ${near(text, lt)}`);
      visit({ raw, name, closing: true, selfClosing: false, attrs: new Map(), at: lt });
      pos = p + 1;
      continue;
    }
    const c = text.charCodeAt(p);
    if (!(isSpace(c) || c === 0x3e || c === 0x2f)) svgFail(`a tag is malformed near ${near(text, lt)}`);
    const r = readAttributes(text, p, raw);
    visit({ raw, name, closing: false, selfClosing: r.selfClosing, attrs: r.attrs, at: lt });
    pos = r.end;
  }
}
