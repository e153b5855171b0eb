import { describe, expect, it } from 'vitest';
import { numberIn, parseField, parseFields, readNumber } from './fields';

const x = { label: 'x', unit: 'cm', what: 'a position' };

describe('parseField', () => {
  it('reads numbers, a decimal comma and surrounding spaces', () => {
    expect(parseField(' 12 ', x)).toEqual({ ok: true, value: 12 });
    expect(parseField('12,5', x)).toEqual({ ok: true, value: 12.5 });
    expect(parseField('-3e-1', x)).toEqual({ ok: true, value: -0.3 });
  });

  it('says what is wrong with empty, non-numeric and infinite input', () => {
    expect(parseField('', x)).toEqual({ ok: false, message: 'x is empty: enter a position in cm' });
    expect(parseField('abc', x)).toEqual({
      ok: false,
      message:
        'x must be a position in cm, got “abc”: write digits with one decimal point or comma (like 12.5 or 12,5)',
    });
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

describe('readNumber: the one reading of every number field', () => {
  it('reads a decimal comma where it can only be one: one comma, no point', () => {
    expect(readNumber('12,5')).toEqual({ ok: true, value: 12.5 });
    expect(readNumber('-0,25')).toEqual({ ok: true, value: -0.25 });
    expect(readNumber(',5')).toEqual({ ok: true, value: 0.5 });
    expect(numberIn('12,5')).toBe(12.5);
  });

  it('refuses, saying why, what could be thousands or decimals', () => {
    for (const t of ['1,234.5', '1.234,5', '1,2,3', '12,,5']) {
      const r = readNumber(t);
      expect(r.ok, t).toBe(false);
      if (!r.ok) expect(r.why).toMatch(/one decimal point or one decimal comma, no thousands separators/);
    }
    expect(parseField('1,234.5', x)).toEqual({
      ok: false,
      message:
        'x must be a position in cm, got “1,234.5”: write one decimal point or one decimal comma, no thousands separators (like 12.5 or 12,5)',
    });
  });

  it('reads only plain decimals: no hex, no spaces inside, nothing overlong or infinite', () => {
    for (const t of ['0x10', '1 2', '12.5.1', '1e', 'Infinity', '1e999', '', '+', '1'.repeat(33)])
      expect(readNumber(t).ok, t).toBe(false);
    expect(numberIn('0x10')).toBeNaN();
    expect(readNumber(' 1e3 ')).toEqual({ ok: true, value: 1000 });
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
