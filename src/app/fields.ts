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

/** Parse one field. Accepts a decimal comma ("12,5") as students type it on some keyboards. */
export function parseField(text: string, spec: FieldSpec): FieldResult {
  const s = text.trim().replace(',', '.');
  // "190°", "5 cm": a degree sign is written against its number.
  const unit = spec.unit.startsWith('°') ? spec.unit : ` ${spec.unit}`;
  const what = spec.what ?? 'a number';
  if (s === '') return { ok: false, message: `${spec.label} is empty: enter ${what} in ${spec.unit}` };
  const v = Number(s);
  if (!Number.isFinite(v))
    return {
      ok: false,
      message: `${spec.label} must be ${what} in ${spec.unit}, got “${text.trim().slice(0, 20)}”`,
    };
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
