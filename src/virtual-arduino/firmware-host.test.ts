import { describe, expect, it } from 'vitest';
import { crc16, frameLine, parseReply, parseStatus } from '../../test-support/virtual-arduino/firmware-host';

describe('firmware host framing (docs/protocol.md section 2)', () => {
  it('CRC-16/CCITT-FALSE check value and the protocol example', () => {
    expect(crc16('123456789')).toBe(0x29b1);
    expect(frameLine('S 9000 -4500 3000 1', 12)).toBe('N12 S 9000 -4500 3000 1*4467');
  });

  it('checks reply CRCs and parses status reports', () => {
    const line = frameLine('ok N3 Q30 R128', null);
    expect(parseReply(line, 5)).toEqual({ text: 'ok N3 Q30 R128', crcOk: true, cycle: 5 });
    expect(parseReply(line.replace('Q30', 'Q31'), 5).crcOk).toBe(false);
    expect(parseReply('ok', 0).crcOk).toBe(false);
    expect(parseStatus('<Run|C:9004,-9003,9001|F:8990,-9020,9000|P:0|Q:30|R:128|N:4|E:1|A:0>')).toEqual({
      state: 'Run',
      commanded: [9004, -9003, 9001],
      feedback: [8990, -9020, 9000],
      pen: 0,
      queueFree: 30,
      rxFree: 128,
      next: 4,
      enabled: 1,
      alarm: 0,
    });
    expect(parseStatus('ok')).toBeNull();
  });
});
