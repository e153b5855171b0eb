/**
 * Reading the page's number fields: text in, a number in the field's unit or a message that says
 * what was wrong and what is allowed ("x is empty: enter a position in cm"). Pure, for the panels.
 */
export type FieldResult =
  { readonly ok: true; readonly value: number } | { readonly ok: false; readonly message: string };

export interface FieldSpec {
  /** What the user sees next to the field: "x", "duration". */
  readonly label: string;
  /** "cm", "deg", "s", "deg/s". */
  readonly unit: string;
  /** What the number is, for the empty-field message: "a position", "an angle". */
  readonly what?: string;
  readonly min?: number;
  readonly max?: number;
  /** min is exclusive (a duration must be > 0). */
  readonly minExclusive?: boolean;
}

const fmt = (v: number) => String(+v.toFixed(3));

/** Longest text read as a number: a field holds a number, not a paragraph. */
const MAX_NUMBER_CHARS = 32;

/** A plain decimal, with an optional exponent: no hex ("0x10"), no "Infinity", no spaces inside. */
const PLAIN_DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d{1,3})?$/;

/**
 * Text to a number, the one reading of every number field in the page. A decimal comma is read as
 * a decimal point where that is unambiguous: one comma and no point ("12,5" is 12.5, as students
 * type it on French, German or Spanish keyboards). Anything else that is not a plain decimal is
 * refused with why: "1,234.5" and "1,2,3" could be thousands or decimals, so they are not guessed.
 */
export function readNumber(
  text: string,
): { readonly ok: true; readonly value: number } | { readonly ok: false; readonly why: string } {
  const t = text.trim();
  if (t.length > MAX_NUMBER_CHARS) return { ok: false, why: `at most ${MAX_NUMBER_CHARS} characters` };
  const commas = t.split(',').length - 1;
  if (commas > 0 && (commas > 1 || t.includes('.')))
    return {
      ok: false,
      why: 'write one decimal point or one decimal comma, no thousands separators (like 12.5 or 12,5)',
    };
  const s = commas === 1 ? t.replace(',', '.') : t;
  if (!PLAIN_DECIMAL.test(s))
    return { ok: false, why: 'write digits with one decimal point or comma (like 12.5 or 12,5)' };
  const v = Number(s);
  if (!Number.isFinite(v)) return { ok: false, why: 'the number is too large' };
  return { ok: true, value: v };
}

/** The number in a field's text, or NaN: for comparing a field with a value it should show. */
export function numberIn(text: string): number {
  const r = readNumber(text);
  return r.ok ? r.value : NaN;
}

/** Parse one field: readNumber, then the field's range, with messages that name the field. */
export function parseField(text: string, spec: FieldSpec): FieldResult {
  // "190°", "5 cm": a degree sign is written against its number.
  const unit = spec.unit.startsWith('°') ? spec.unit : ` ${spec.unit}`;
  const what = spec.what ?? 'a number';
  if (text.trim() === '')
    return { ok: false, message: `${spec.label} is empty: enter ${what} in ${spec.unit}` };
  const r = readNumber(text);
  if (!r.ok)
    return {
      ok: false,
      message: `${spec.label} must be ${what} in ${spec.unit}, got “${text.trim().slice(0, 20)}”: ${r.why}`,
    };
  const v = r.value;
  const { min, max } = spec;
  const low = min !== undefined && (spec.minExclusive ? v <= min : v < min);
  const high = max !== undefined && v > max;
  if (low || high) {
    const range =
      min !== undefined && max !== undefined
        ? spec.minExclusive
          ? `more than ${fmt(min)} and at most ${fmt(max)}${unit}`
          : `from ${fmt(min)} to ${fmt(max)}${unit}`
        : min !== undefined
          ? `${spec.minExclusive ? 'above' : 'at least'} ${fmt(min)}${unit}`
          : `at most ${fmt(max!)}${unit}`;
    return { ok: false, message: `${spec.label} = ${fmt(v)}${unit} is out of range: allowed ${range}` };
  }
  return { ok: true, value: v };
}

/** Parse several fields; all values, or every message (one per bad field, in order). */
export function parseFields<K extends string>(
  texts: Readonly<Record<K, string>>,
  specs: Readonly<Record<K, FieldSpec>>,
):
  | { ok: true; values: Record<K, number> }
  | { ok: false; errors: Partial<Record<K, string>>; messages: string[] } {
  const values = {} as Record<K, number>;
  const errors: Partial<Record<K, string>> = {};
  const messages: string[] = [];
  for (const k of Object.keys(specs) as K[]) {
    const r = parseField(texts[k] ?? '', specs[k]);
    if (r.ok) values[k] = r.value;
    else {
      errors[k] = r.message;
      messages.push(r.message);
    }
  }
  return messages.length ? { ok: false, errors, messages } : { ok: true, values };
}
