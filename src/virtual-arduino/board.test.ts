/**
 * The Virtual Arduino's USB cable (board.ts): what the host gets when it opens the port late, and
 * what it does not get while the port is closed.
 */
import { beforeAll, expect, it } from 'vitest';
import { buildFirmware } from '../../tools/firmware-image';
import { VirtualBoard } from './board';

let hex = '';
beforeAll(() => {
  hex = buildFirmware();
}, 180_000);

const text = (b: Uint8Array) => String.fromCharCode(...b);

it(
  'a first open long after power-on still gets the banner; a closed port passes nothing; a reopen resets',
  { timeout: 60_000 },
  () => {
    const board = new VirtualBoard(hex);
    // Powered up, nobody listening yet (the page was busy): the firmware boots and prints.
    board.rig.vm.runMs(600);
    expect(board.takeOutput()).toHaveLength(0); // nothing flows before the port is open
    board.open();
    const first = text(board.takeOutput());
    expect(first).toMatch(/^Arm3R 0\.1\.0 proto:1 caps:/);
    expect(first).toContain('[MSG:settings');
    expect(board.telemetry().resets.external).toBe(0);
    // Closed: what the firmware sends is lost, as on a cable nobody holds.
    board.close();
    board.write(Uint8Array.from('$L\n', (c) => c.charCodeAt(0)));
    board.rig.vm.runMs(200);
    expect(board.takeOutput()).toHaveLength(0);
    // Opened again: DTR resets the board, and the host hears the new banner, not the old output.
    board.open();
    board.rig.vm.runMs(600);
    const again = text(board.takeOutput());
    expect(board.telemetry().resets.external).toBe(1);
    expect(again).toMatch(/^Arm3R 0\.1\.0 proto:1 caps:/);
  },
);
