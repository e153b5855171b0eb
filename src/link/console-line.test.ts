/** A console line: refused before sending, and what it changes, read as the firmware reads it. */
import { describe, expect, it } from 'vitest';
import { consoleLineEffect, consoleLineError } from './console-line';

describe('console lines', () => {
  it('refuses framing, overlong and non-ASCII lines in the page’s words', () => {
    expect(consoleLineError('')).toMatch(/^Type a command first/);
    expect(consoleLineError('N3 $I*1234')).toMatch(/without a line number or checksum/);
    expect(consoleLineError('M ' + '1'.repeat(70))).toMatch(
      /^That line is 72 characters; the board takes at most 64/,
    );
    expect(consoleLineError('M 1 2 3 é')).toBe('Only printable ASCII characters can be sent.');
    expect(consoleLineError('$L')).toBeNull();
  });

  it('knows what a line changes, by src/protocol’s parser (case as the firmware takes it)', () => {
    expect(consoleLineEffect('$L 1 0 18000 20000')).toMatchObject({ limits: true, calibration: null });
    expect(consoleLineEffect('$L')).toMatchObject({ limits: false });
    expect(consoleLineEffect('$r')).toMatchObject({ limits: true, calibration: 'unsaved' });
    expect(consoleLineEffect('$C 2 -9000 -1 1000 1500').calibration).toBe('unsaved');
    expect(consoleLineEffect('$C 4 1100 1900 300').calibration).toBe('unsaved');
    expect(consoleLineEffect('$C').calibration).toBeNull();
    expect(consoleLineEffect('$S').calibration).toBe('saved');
    expect(consoleLineEffect('$x').clearsFault).toBe(true);
    expect(consoleLineEffect('$E 0').servos).toBe(false);
    expect(consoleLineEffect('$E 1').servos).toBe(true);
    expect(consoleLineEffect('hello')).toEqual({
      limits: false,
      clearsFault: false,
      calibration: null,
      servos: null,
    });
  });
});
