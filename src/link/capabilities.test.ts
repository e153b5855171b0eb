/**
 * The typed capabilities of a serial link (servo power and calibration), on the real firmware:
 * every line is built by src/protocol, and the link's status says what changed (servos limp,
 * calibration not saved), so the App knows without reading the wire.
 */
import { describe, expect, it } from 'vitest';
import type { Connection } from '../connection/types';
import { D, opened } from '../../test-support/link/firmware-connection';

const FIRMWARE = { timeout: 300_000 };

describe('SerialLinkConnection: servo power and calibration as typed Connection methods', () => {
  it(
    'setServosEnabled sends $E and the status says the servos are limp, then on again',
    FIRMWARE,
    async () => {
      const { link, c } = await opened();
      const conn: Connection = c;
      expect(conn.status().servosEnabled).toBe(true);
      await link.settle(conn.setServosEnabled!(false));
      expect(link.writtenLines().at(-1)).toMatch(/^N\d+ \$E 0\*[0-9A-F]{4}$/);
      expect(conn.status().servosEnabled).toBe(false);
      await link.run(500); // status reports: the board's own word agrees
      expect(conn.status().servosEnabled).toBe(false);
      const refused = conn.moveTo([90 * D, -90 * D, 90 * D]).catch((e: Error) => e.message);
      await link.run(100);
      expect(await refused).toMatch(/servos off, send \$E 1 \(error 28\)/);
      await link.settle(conn.setServosEnabled!(true));
      await link.run(500);
      expect(conn.status().servosEnabled).toBe(true);
    },
  );

  it('calibration: read, write, save, restore; the status says when it is not saved', FIRMWARE, async () => {
    const { link, c } = await opened();
    const cal = c.calibration;
    const read = await link.settle(cal.read());
    expect(read).toEqual([
      { joint: 1, offset: 9000, dir: 1, uspd: 1000, center: 1500 },
      { joint: 2, offset: -9000, dir: -1, uspd: 1000, center: 1500 },
      { joint: 3, offset: 9000, dir: 1, uspd: 1000, center: 1500 },
    ]);
    expect(c.status().calibrationUnsaved).toBe(false);
    await link.settle(cal.write(1, { offset: 8850, dir: 1, uspd: 1000, center: 1500 }));
    expect(link.writtenLines().at(-1)).toMatch(/^N\d+ \$C 1 8850 1 1000 1500\*[0-9A-F]{4}$/);
    expect(c.status().calibrationUnsaved).toBe(true);
    expect((await link.settle(cal.read()))[0]!.offset).toBe(8850);
    await link.settle(cal.save());
    expect(c.status().calibrationUnsaved).toBe(false);
    await link.settle(cal.restore());
    expect(c.status().calibrationUnsaved).toBe(true);
    expect((await link.settle(cal.read()))[0]!.offset).toBe(9000);
    // A value the firmware refuses is refused before a byte is sent, naming the field and range.
    const before = link.written().length;
    await expect(cal.write(2, { offset: 20000, dir: -1, uspd: 1000, center: 1500 })).rejects.toThrow(
      /offset \(0\.01 deg\) must be an integer in -18000\.\.18000, got 20000/,
    );
    expect(link.written().length).toBe(before);
  });

  it(
    'a console line that changes the calibration is seen too (parsed by src/protocol)',
    FIRMWARE,
    async () => {
      const { link, c } = await opened();
      await link.settle(c.raw('$C 3 9100 1 1000 1500'));
      expect(c.status().calibrationUnsaved).toBe(true);
      await link.settle(c.raw('$S'));
      expect(c.status().calibrationUnsaved).toBe(false);
    },
  );
});
