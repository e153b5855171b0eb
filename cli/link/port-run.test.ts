/**
 * `arm3r run --port` end to end without a board: the command's runOnBoard on serialport's
 * MockBinding (a port in memory, through the real SerialPortStream and our adapter), whose other
 * end is bridged to the Virtual Arduino (our shipped firmware in avr8js), the link's timers on the
 * board's simulated clock.
 */
import { afterEach, describe, expect, it } from 'vitest';
import { SerialPortMock } from 'serialport';
import { PAPER } from '../../src/arm';
import { parseProgram } from '../../src/program';
import { runOnBoard } from '../commands/run';
import { shippedHex } from '../firmware-files';
import { serialTransport, type PortLike } from './serial-transport';
import { BoardDesk } from '../../src/virtual-arduino/desk';

const PATH = '/dev/ttyMEGA';
afterEach(() => SerialPortMock.binding.reset());

const program = parseProgram({
  arm3r: 'program',
  version: 1,
  name: 'Over the mock port',
  steps: [
    { kind: 'home' },
    { kind: 'pen', pen: 'down' },
    { kind: 'line', pose: { x: 16, y: 10, phi: 45 }, duration: 'auto' },
    { kind: 'pen', pen: 'up' },
  ],
});

describe(
  'arm3r run --port, over serialport’s MockBinding to the Virtual Arduino',
  { timeout: 600_000 },
  () => {
    it('opens the link, runs the program and reports where the arm ended', async () => {
      if (!program.ok) throw new Error(program.message);
      SerialPortMock.binding.createPort(PATH, { record: true });
      const port = new SerialPortMock({ path: PATH, baudRate: 115200, autoOpen: false });
      const transport = await serialTransport(port as unknown as PortLike);
      // The cable: what the host wrote to the mock port goes to the board; the board's bytes come
      // back as the port's received data.
      let forwarded = 0;
      let cable: ReturnType<BoardDesk['openTransport']> | null = null;
      const desk = new BoardDesk(await shippedHex(), {
        afterStep: () => {
          const rec = port.port!.recording;
          if (cable && rec.length > forwarded) {
            void cable.write(Uint8Array.from(rec.subarray(forwarded)));
            forwarded = rec.length;
          }
        },
      });
      cable = desk.openTransport();
      cable.onData((b) => port.port!.emitData(Buffer.from(b)));
      let out = '';
      let err = '';
      const io = { stdout: (t: string) => (out += t), stderr: (t: string) => (err += t), cwd: '.' };
      await desk.settle(
        runOnBoard(io, PAPER, program.program, { transport, path: PATH, clock: desk.clock }, true),
        120_000,
        'the run',
      );
      expect(err).toMatch(/^checked: 4 steps, .*\nstep 1\/4: Home\nstep 2\/4: Pen down\n/);
      const s = JSON.parse(out) as {
        jointsDeg: number[];
        pose: { x: number; y: number; phi: number };
        lcd: null;
      };
      expect(s.lcd).toBeNull(); // not readable over the link
      expect(Math.abs(s.pose.x - 16)).toBeLessThan(0.01);
      expect(Math.abs(s.pose.y - 10)).toBeLessThan(0.01);
      expect(Math.abs(s.pose.phi - 45)).toBeLessThan(0.01);
      expect(port.isOpen).toBe(false); // the run closed the port
    });
  },
);
