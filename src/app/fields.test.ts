import { describe, expect, it } from 'vitest';
import { parseField, parseFields } from './fields';

const x = { label: 'x', unit: 'cm', what: 'a position' };

describe('parseField', () => {
  it('reads numbers, a decimal comma and surrounding spaces', () => {
    expect(parseField(' 12 ', x)).toEqual({ ok: true, value: 12 });
    expect(parseField('12,5', x)).toEqual({ ok: true, value: 12.5 });
    expect(parseField('-3e-1', x)).toEqual({ ok: true, value: -0.3 });
  });

  it('says what is wrong with empty, non-numeric and infinite input', () => {
    expect(parseField('', x)).toEqual({ ok: false, message: 'x is empty: enter a position in cm' });
    expect(parseField('abc', x)).toEqual({ ok: false, message: 'x must be a position in cm, got “abc”' });
    expect(parseField('Infinity', x).ok).toBe(false);
    expect(parseField('NaN', x).ok).toBe(false);
  });

  it('checks ranges and says what is allowed', () => {
    const d = { label: 'duration', unit: 's', min: 0, minExclusive: true, max: 60 };
    expect(parseField('0', d)).toEqual({
      ok: false,
      message: 'duration = 0 s is out of range: allowed more than 0 and at most 60 s',
    });
    expect(parseField('61', d).ok).toBe(false);
    expect(parseField('60', d)).toEqual({ ok: true, value: 60 });
    expect(parseField('-1', { label: 'V', unit: 'deg/s', min: 0 })).toEqual({
      ok: false,
      message: 'V = -1 deg/s is out of range: allowed at least 0 deg/s',
    });
  });
});

describe('parseFields', () => {
  it('returns every bad field, keyed, in order', () => {
    const specs = { x, y: { ...x, label: 'y' }, phi: { label: 'phi', unit: 'deg' } };
    const r = parseFields({ x: '1', y: '', phi: 'z' }, specs);
    expect(r.ok).toBe(false);
    if (!r.ok) {
      expect(Object.keys(r.errors)).toEqual(['y', 'phi']);
      expect(r.messages).toHaveLength(2);
    }
    expect(parseFields({ x: '1', y: '2', phi: '90' }, specs)).toEqual({
      ok: true,
      values: { x: 1, y: 2, phi: 90 },
    });
  });
});
