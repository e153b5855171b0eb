/**
 * `arm3r flash`: our firmware (or a student's own .hex) onto a Mega 2560 through its STK500v2
 * bootloader with src/flash's flashImage, as the page's Install does: reset into the bootloader,
 * check the chip, write every page, read it back, start the program. Progress on stderr.
 * --virtual flashes a Virtual Arduino that has only the Mega's real bootloader (the image the
 * page ships for its Virtual Arduino), then checks that our firmware's banner comes up.
 */
import type { Command } from 'commander';
import { realClock, within, type Clock } from '../../src/clock';
import { flashImage, type FlashFailure, type FlashProgress, type FlashReport } from '../../src/flash';
import { ProgramOutput } from '../../src/flash/program-output';
import type { ByteTransport } from '../../src/link/transport';
import { numberIn } from '../args';
import { CliError, EXIT, linkFailure, usage } from '../exit-codes';
import { bootloaderHex, shippedHex, SHIPPED_HEX } from '../firmware-files';
import { readTextFile, type CliIo } from '../io';
import { openSerialPort, pulseReset, type SerialTransport } from '../link/serial-transport';
import { BoardDesk } from '../../src/virtual-arduino/desk';

/** An Intel HEX file of the whole 256 kB flash is about 720 kB; more is not an image for this chip. */
export const MAX_HEX_BYTES = 1_000_000;
/** Board time a flash may take on the Virtual Arduino (avrdude needs about 6 s for 25 kB). */
const VIRTUAL_FLASH_MS = 120_000;

interface FlashCliOptions {
  port?: string;
  virtual?: boolean;
  hex?: string;
  baud: number;
}

/** Progress lines on stderr: each phase once, then every 10% of it. */
function progressPrinter(io: CliIo): (p: FlashProgress) => void {
  let last = '';
  return (p) => {
    const tenth = p.total > 0 ? Math.floor((10 * p.done) / p.total) : 0;
    const key = `${p.phase} ${p.round} ${tenth}`;
    if (key === last) return;
    last = key;
    const round = p.round > 1 ? ` (round ${p.round})` : '';
    if (p.phase === 'write' || p.phase === 'verify')
      io.stderr(`${p.phase}${round}: ${tenth * 10}% (${p.done} of ${p.total} bytes)\n`);
    else io.stderr(`${p.phase}${round}\n`);
  };
}

function failed(f: FlashFailure): CliError {
  // An image that is not Intel HEX or does not fit is the user's file: bad usage.
  return f.kind === 'image' ? usage(`--hex: ${f.message}`) : linkFailure(f.message);
}

function reportText(r: FlashReport, where: string): string {
  return (
    `Flashed ${r.bytes} bytes (${r.pages} pages) to ${where} through its bootloader ${r.bootloader} ` +
    `and verified them: ${(r.ms.total / 1000).toFixed(2)} s (write ${(r.ms.write / 1000).toFixed(2)} s, ` +
    `verify ${(r.ms.verify / 1000).toFixed(2)} s).\n`
  );
}

/** The program's output is shown for this long after it starts (board time). */
const OUTPUT_MS = 3000;

/** Collects what the board sends after the flash: the banner of our firmware, or a program's output. */
function outputWatch(t: ByteTransport): { banner(): string | null; output: ProgramOutput } {
  let text = '';
  const output = new ProgramOutput();
  t.onData((b) => {
    output.push(b);
    if (text.length < 4096) text += String.fromCharCode(...b);
  });
  // The whole line (the banner ends `*<crc>` and a line end), without its CRC.
  return { banner: () => /(Arm3R [^\r\n*]*)(\*[0-9A-F]{4})?\r?\n/.exec(text)?.[1] ?? null, output };
}

async function flashVirtual(io: CliIo, hex: string): Promise<void> {
  const desk = new BoardDesk(null, { bootloader: await bootloaderHex(), stepMs: 0.25, failure: linkFailure });
  const t = desk.openTransport();
  const r = await desk.settle(
    flashImage(t, hex, {
      onProgress: progressPrinter(io),
      reset: () => desk.reset(),
      clock: desk.clock,
      ...(io.interrupt ? { signal: io.interrupt } : {}),
    }),
    VIRTUAL_FLASH_MS,
    'flashing the Virtual Arduino',
  );
  if (!r.ok) throw failed(r.failure);
  const watch = outputWatch(t);
  const deadline = desk.now() + OUTPUT_MS;
  while (watch.banner() === null && desk.now() < deadline) await desk.run(10);
  io.stdout(reportText(r.report, 'the Virtual Arduino'));
  const banner = watch.banner();
  if (banner !== null) io.stdout(`The board started: ${banner}\n`);
  else {
    // A student's own program: what it printed is the only way to see it ran.
    const o = watch.output;
    const seconds = OUTPUT_MS / 1000;
    io.stdout(
      o.empty
        ? `The board started its program, which printed nothing on its serial port in its first ${seconds} s.\n`
        : `The board started its program; what it printed on its serial port in its first ${seconds} s` +
            `${o.dropped ? ` (the last ${o.text().split('\n').length} lines)` : ''}:\n${o.text()}\n`,
    );
  }
  await t.close();
}

/** A board on a serial port, opened: what flashOnPort needs (tests give a mock port and a clock). */
export interface FlashPort {
  readonly transport: SerialTransport;
  readonly path: string;
  readonly baud: number;
  /** Timers (default: the wall clock). */
  readonly clock?: Clock;
}

/** How long closing the port may take after a flash (a wedged port may never close). */
const CLOSE_MS = 2000;

/**
 * Flashes `hex` to the board on an open port, then closes it. A port that cannot pulse DTR/RTS
 * does not stop it: opening the port has reset a Mega already, so the flasher carries on without
 * resets (as avrdude does) and says so on stderr.
 */
export async function flashOnPort(io: CliIo, hex: string, port: FlashPort): Promise<void> {
  const { transport: t, path, baud } = port;
  const clock = port.clock ?? realClock;
  const sleep = (ms: number) => new Promise<void>((r) => clock.setTimeout(r, ms));
  try {
    const r = await flashImage(t, hex, {
      onProgress: progressPrinter(io),
      onNotice: (m) => io.stderr(`note: ${m}\n`),
      reset: () => pulseReset(t, sleep),
      clock,
      baud,
      ...(io.interrupt ? { signal: io.interrupt } : {}),
    });
    if (!r.ok) throw failed(r.failure);
    io.stdout(reportText(r.report, `the board on ${path}`));
  } finally {
    await within(clock, CLOSE_MS, t.close()).catch(() => undefined);
  }
}

export async function runFlash(io: CliIo, o: FlashCliOptions): Promise<void> {
  if (!o.virtual === !o.port)
    throw usage(
      'say which board: --port <path> (a Mega on a serial port) or --virtual (a Virtual Arduino), one of them',
    );
  const hex =
    o.hex === undefined ? await shippedHex() : await readTextFile(io, o.hex, '--hex', MAX_HEX_BYTES);
  io.stderr(`image: ${o.hex ?? SHIPPED_HEX}\n`);
  if (o.port)
    await flashOnPort(io, hex, {
      transport: await openSerialPort(o.port, o.baud),
      path: o.port,
      baud: o.baud,
    });
  else await flashVirtual(io, hex);
}

export function flashCommand(program: Command, io: CliIo): void {
  program
    .command('flash')
    .summary('install the Arm3R firmware (or your own .hex) on a Mega 2560')
    .description(
      'Write the Arm3R firmware (default: the image the page ships) or --hex FILE to an Arduino Mega 2560 through ' +
        'its STK500v2 bootloader, as the page’s Install does: reset, check the chip, write, read back, start it. ' +
        'Progress on stderr. --virtual flashes a Virtual Arduino that has only the Mega’s real bootloader.',
    )
    .option('--port <path>', 'the board’s serial port (e.g. /dev/ttyACM0, COM3)')
    .option('--virtual', 'flash a Virtual Arduino (the Mega’s bootloader in avr8js) instead of a board')
    .option(
      '--hex <file>',
      `an Intel HEX image (at most ${MAX_HEX_BYTES} bytes); default: web/public/firmware/arm3r.hex`,
    )
    .option('--baud <rate>', 'the bootloader’s serial speed', numberIn(1200, 2_000_000, 'baud'), 115200)
    .addHelpText(
      'after',
      `\nExamples:\n  arm3r flash --port /dev/ttyACM0\n  arm3r flash --virtual --hex blink.hex\n\nExit codes: 0 flashed and verified, ${EXIT.usage} bad usage (or a file that is not Intel HEX for this chip),\n${EXIT.link} the board failed (no bootloader, another chip, unplugged, verify mismatch).`,
    )
    .action((o: FlashCliOptions) => runFlash(io, o));
}
