/**
 * The boards behind the e2e mock of `navigator.serial` (e2e/serial/mock-serial.ts): the real Arm3R
 * firmware (the shipped image) after the Mega's real bootloader, as the Virtual Arduino runs them,
 * one simulated Mega in its own Web Worker per mocked board, powered up when its port is first
 * opened; or a board with only its bootloader (its application erased). So the serial tests talk
 * to the firmware itself, not to a copy of its protocol. The mock models what Chrome's Web Serial
 * does around it (the streams, their errors, split reads, unplugging, several ports); this hands
 * it each board's cable, its DTR line and its reset button.
 *
 * The page's Web Serial link runs on the clock of the board it opened last (webSerialTiming), as
 * the Virtual Arduino's link does (and its flasher on that board's reported time, as the Virtual
 * Arduino's flasher does), so a machine too busy to simulate in real time slows the host
 * down with the board instead of timing out on it. A board the mock scripts itself (another
 * sketch, an empty board: what the real firmware cannot be) runs on the wall clock.
 *
 * Installed only in the e2e build (./index.ts), and only when the mock is there.
 */
import { realClock } from '../../src/clock';
import type { ByteTransport } from '../../src/link/transport';
import { ARM3R_HEX_URL, VirtualArduino } from '../connection/virtual-arduino';
import { webSerialTiming } from '../connection/webserial';
import { FollowingClock } from './following-clock';

/** One simulated board, as the mock sees it. */
export interface SimulatedBoard {
  /** Plugs into the board's port (opening resets it, except on the first open after power-on). */
  open(): Promise<ByteTransport>;
  /** DTR went from off to on (Web Serial's setSignals): the Mega's capacitor resets the board into its bootloader. */
  dtrAsserted(): void;
  /** The reset button: the firmware restarts, the port stays open. */
  pressReset(): void;
  /**
   * A hand moves the arm while its servos are off: its pots then read these joint angles (0.01
   * deg, with the firmware's default calibration). Resolves false, moving nothing, while the
   * servos hold the arm.
   */
  moveByHand(jointCentideg: readonly number[]): Promise<boolean>;
}

/** What is on a board: its application and whether it has the Mega's bootloader. */
export interface BoardMaking {
  /** Arm3R's firmware (default), or none: an erased application. */
  readonly program?: 'arm3r' | 'none';
  /** False: no bootloader (programmed over ISP): every reset starts the application at once. */
  readonly bootloader?: boolean;
}

/**
 * docs/protocol.md 5.4's default calibration (what a new board's EEPROM gives): joint angle =
 * offset + dir x servo angle, offsets 90, -90, 90 deg, directions 1, -1, 1.
 */
const DEFAULT_OFFSET_DEG = [90, -90, 90];
const DEFAULT_DIR = [1, -1, 1];

/** What the mock gets from the e2e build. */
export interface SerialBoards {
  /** The board behind the mock's board `index`: Arm3R, or only its bootloader (`program` 'none'). */
  board(index: number, making?: BoardMaking): SimulatedBoard;
  /** A board the mock scripts itself is opened: the link's clock is the wall clock. */
  scriptedOpened(): void;
}

declare global {
  interface Window {
    __serialMock?: { attachBoards(boards: SerialBoards): void };
  }
}

export function installSerialBoardHook(): void {
  const mock = window.__serialMock;
  if (!mock) return;
  const clock = new FollowingClock();
  const flashClock = new FollowingClock();
  webSerialTiming.clock = clock;
  webSerialTiming.flashClock = flashClock;
  const boards = new Map<number, SimulatedBoard>();
  const bootloader = new URL('firmware/bootloader/stk500boot_v2_mega2560.hex', document.baseURI).href;
  const create = (making: BoardMaking): SimulatedBoard => {
    const va = new VirtualArduino(ARM3R_HEX_URL, making.bootloader === false ? null : bootloader);
    if (making.program === 'none') va.eraseProgram(); // before its first power-up: it starts erased
    return {
      open: async () => {
        const t = await va.openTransport();
        clock.follow(va.clock);
        flashClock.follow(va.flashClock);
        return t;
      },
      dtrAsserted: () => void va.pulseDtr(),
      pressReset: () => va.pressReset(),
      moveByHand: (f) => va.moveByHand(f.map((v, j) => DEFAULT_DIR[j]! * (v / 100 - DEFAULT_OFFSET_DEG[j]!))),
    };
  };
  mock.attachBoards({
    board: (i, making = {}) => {
      let b = boards.get(i);
      if (!b) boards.set(i, (b = create(making)));
      return b;
    },
    scriptedOpened: () => {
      clock.follow(realClock);
      flashClock.follow(realClock);
    },
  });
}
