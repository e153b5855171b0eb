/**
 * Flashing a Mega 2560 through its STK500v2 bootloader (stk500boot_v2_mega2560, what every Mega
 * and its clones ship), as avrdude -c wiring -D does, with recovery from the faults of a real
 * cable. docs/flashing.md explains each step and the figures.
 *
 * 1. Sync: (reset the board into the bootloader, if the caller can) then send sign-on every
 *    exchange timeout (about 50 ms) for `syncWindowMs`: after a reset the bootloader listens for
 *    about 0.83 s before it starts the application. No answer: `no-bootloader`, after one more
 *    reset when there is a reset to use.
 * 2. Identify: the bootloader's version, programming mode, the signature; another chip is
 *    refused in plain words before anything is written.
 * 3. Write pages 0..n-1 in order, every page up to the image's end (erased bytes too). The
 *    bootloader erases one page per write, at its own erase pointer that starts at page 0 and
 *    moves on by one page per write; writing every page in order keeps it in step (a repeated
 *    write only moves it ahead, which is harmless). A load-address precedes the first page and
 *    any page whose previous attempt failed (the bootloader moves its address after each read
 *    and write, so after an unanswered attempt it is unknown).
 * 4. Verify: read every page back. A difference (a reset mid-way, two damaged bytes cancelling
 *    in the XOR checksum) sends it back to step 3 once, after a chip erase, which this
 *    bootloader refuses but which sets its erase pointer back to page 0.
 * 5. Leave programming mode: the bootloader starts the application.
 *
 * The bootloader stopping answering mid-way (a reset during a page's erase, a stall longer than
 * its 5 s) is met by resetting the board and starting again from step 1, at most `resets`
 * times. Everything is bounded: attempts per command, per page, resets, rounds.
 */
import { realClock, TIMED_OUT, within, type Clock } from '../clock';
import type { ByteTransport } from '../link/transport';
import { ClientError, Stk500Client, type Outcome } from './client';
import * as cmd from './commands';
import { ATMEGA2560, describeSignature, sameSignature, type ChipGeometry } from './device';
import { BOOTLOADER_INTACT, hexAddress, whereItStopped, type FlashFailure } from './failure';
import { HexFormatError, parseIntelHex } from './intel-hex';

export type FlashPhase = 'sync' | 'write' | 'verify' | 'leave' | 'done';

export interface FlashProgress {
  readonly phase: FlashPhase;
  /** Bytes written (write) or checked (verify) so far in this round, of `total`. */
  readonly done: number;
  readonly total: number;
  /** 1 for the first write and verify, 2 when a difference sent it round again. */
  readonly round: number;
}

export interface FlashOptions {
  readonly onProgress?: (p: FlashProgress) => void;
  readonly signal?: AbortSignal;
  /**
   * Resets the board into its bootloader (Web Serial: a DTR/RTS pulse with setSignals). Without
   * it the board must have been reset just before (opening the port resets a Mega) and the
   * flasher cannot recover by resetting.
   */
  readonly reset?: () => Promise<void>;
  /**
   * Told things the user should know that do not stop the flash (a port that cannot reset the
   * board, so the flasher carries on without resets), in plain words.
   */
  readonly onNotice?: (message: string) => void;
  /** Timers (default: the wall clock); tests pass the simulated board's. */
  readonly clock?: Clock;
  readonly baud?: number;
  /** Latency allowance per exchange (default 50 ms). */
  readonly slackMs?: number;
  /** How long to keep asking for sign-on after a reset (default 1000 ms; the bootloader listens ~830 ms). */
  readonly syncWindowMs?: number;
  /** Resets the flasher may use to recover, after the first (default 3). */
  readonly resets?: number;
  readonly chip?: ChipGeometry;
}

export interface FlashReport {
  /** Bytes written and verified (whole pages, up to the image's end). */
  readonly bytes: number;
  readonly pages: number;
  /** The bootloader's sign-on name and version ("AVRISP_2", "2.10"). */
  readonly bootloader: string;
  readonly signature: readonly number[];
  /** Clock milliseconds in each step, and in all. */
  readonly ms: {
    readonly sync: number;
    readonly write: number;
    readonly verify: number;
    readonly total: number;
  };
  readonly resends: number;
  readonly damaged: number;
  readonly timeouts: number;
  /** Write-and-verify rounds (1 unless a difference was found). */
  readonly rounds: number;
  /** Writes started again from page 0 after the bootloader read past its buffer (see writeAll). */
  readonly restarts: number;
  /** Resets used to recover (not counting the first). */
  readonly recoveries: number;
  /** Whether the bootloader answered leave-programming-mode (else it starts the program within 5 s). */
  readonly left: boolean;
}

export type FlashResult =
  | { readonly ok: true; readonly report: FlashReport }
  | { readonly ok: false; readonly failure: FlashFailure };

/** Page erase + page write at the datasheet's 4.5 ms each, plus the bootloader filling its buffer. */
const PAGE_WORK_MS = 10;
/** Attempts at one page before the bootloader counts as gone (1% noise needs ~16 on average). */
const PAGE_ATTEMPTS = 400;
/** No well-formed answer for this long while working = the bootloader is gone. */
const SILENCE_MS = 2000;
/** Write-and-verify rounds before a difference is reported. */
const ROUNDS = 3;
/** Writes started again from page 0 because the bootloader read a message past its buffer. */
const RESTARTS = 4;
/** Reads of a page that differs, to tell a damaged read from a wrong page. */
const CONFIRM_READS = 3;
/**
 * The caller's reset may take this long (a DTR pulse and its settling are 100 ms); longer, and it
 * counts as failed. Short enough that the bootloader started by opening the port (it listens for
 * about 0.83 s) is still listening when the flasher carries on without the reset.
 */
const RESET_MS = 500;

function firstDifference(a: Uint8Array, b: Uint8Array): number {
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return i;
  return -1;
}

class Fail extends Error {
  constructor(readonly failure: FlashFailure) {
    super(failure.message);
  }
}

/** Turns the image argument into bytes from address 0, or a failure. */
export function imageBytes(image: string | Uint8Array, chip: ChipGeometry): Uint8Array | FlashFailure {
  const app = `the ${chip.name}'s application section (${chip.appBytes.toLocaleString('en')} bytes)`;
  if (typeof image !== 'string') {
    if (image.length === 0) return { kind: 'image', message: 'The image is empty.' };
    if (image.length > chip.appBytes) {
      return {
        kind: 'image',
        message: `The image is ${image.length.toLocaleString('en')} bytes; it does not fit ${app}.`,
      };
    }
    return image;
  }
  try {
    const img = parseIntelHex(image, { limit: chip.appBytes, region: app });
    return img.bytes.subarray(0, img.end);
  } catch (e) {
    if (!(e instanceof HexFormatError)) throw e;
    const hint = /runs past/.test(e.message)
      ? ' A file exported “with_bootloader” holds the bootloader too: pick the .hex without it.'
      : '';
    return { kind: 'image', message: `This is not an image Arm3R can install: ${e.message}.${hint}` };
  }
}

export async function flashImage(
  transport: ByteTransport,
  image: string | Uint8Array,
  options: FlashOptions = {},
): Promise<FlashResult> {
  const chip = options.chip ?? ATMEGA2560;
  const bytes = imageBytes(image, chip);
  if (!(bytes instanceof Uint8Array)) return { ok: false, failure: bytes };
  const run = new FlashRun(transport, bytes, chip, options);
  try {
    return { ok: true, report: await run.run() };
  } catch (e) {
    if (e instanceof Fail) return { ok: false, failure: e.failure };
    if (e instanceof ClientError) return { ok: false, failure: run.clientFailure(e) };
    throw e;
  } finally {
    run.dispose();
  }
}

type Step = 'start' | 'write' | 'verify' | 'leave';

class FlashRun {
  private readonly client: Stk500Client;
  private readonly clock: Clock;
  private readonly pages: number;
  private readonly image: Uint8Array;
  private step: Step = 'start';
  private page = 0;
  /** The page the bootloader's address points at, when known. */
  private addressPage: number | null = null;
  private heardAt: number;
  private round = 1;
  private restarts = 0;
  private recoveries = 0;
  private bootloader = '';
  private signature: number[] = [];
  /** Why the caller's reset failed, once it has: no reset is tried after that. */
  private resetFailed: string | null = null;

  constructor(
    transport: ByteTransport,
    bytes: Uint8Array,
    private readonly chip: ChipGeometry,
    private readonly opts: FlashOptions,
  ) {
    this.clock = opts.clock ?? realClock;
    this.client = new Stk500Client(transport, {
      clock: this.clock,
      ...(opts.baud !== undefined ? { baud: opts.baud } : {}),
      ...(opts.slackMs !== undefined ? { slackMs: opts.slackMs } : {}),
      ...(opts.signal ? { signal: opts.signal } : {}),
    });
    this.pages = Math.ceil(bytes.length / chip.pageBytes);
    this.image = new Uint8Array(this.pages * chip.pageBytes).fill(0xff);
    this.image.set(bytes);
    this.heardAt = this.clock.now();
  }

  dispose(): void {
    this.client.dispose();
  }

  async run(): Promise<FlashReport> {
    const t0 = this.clock.now();
    let tSync = 0;
    let writeMs = 0;
    let verifyMs = 0;
    let connected = false;
    for (;;) {
      try {
        if (!connected) {
          const tc = this.clock.now();
          await this.connect(this.recoveries === 0);
          tSync += this.clock.now() - tc;
          connected = true;
        }
        const tw = this.clock.now();
        const clean = await this.writeAll();
        const tv = this.clock.now();
        writeMs += tv - tw;
        if (!clean && this.restarts < RESTARTS) {
          this.restarts++;
          await this.restartErase();
          continue;
        }
        const bad = await this.verifyAll();
        verifyMs += this.clock.now() - tv;
        if (bad === null) break;
        if (this.round >= ROUNDS) {
          throw new Fail({
            kind: 'verify',
            address: bad,
            message:
              `The board's flash differs from the image at ${hexAddress(bad)} after writing it ${ROUNDS} times. ` +
              `${BOOTLOADER_INTACT}; if it keeps failing, try another USB cable or port.`,
          });
        }
        this.round++;
        await this.restartErase();
      } catch (e) {
        if (!(e instanceof ClientError && e.kind === 'no-answer') || !this.canRecover()) throw e;
        // The bootloader went quiet (a reset mid-way, a stall past its 5 s, a damaged size byte
        // that has it waiting for thousands of bytes): reset it and start again from page 0,
        // where a new bootloader's erase pointer is.
        this.recoveries++;
        this.round = 1;
        connected = false;
      }
    }
    this.step = 'leave';
    this.progress('leave', 0);
    const left = await this.leave();
    this.progress('done', this.image.length);
    const s = this.client.stats;
    return {
      bytes: this.image.length,
      pages: this.pages,
      bootloader: this.bootloader,
      signature: this.signature,
      ms: { sync: tSync, write: writeMs, verify: verifyMs, total: this.clock.now() - t0 },
      resends: s.resends,
      damaged: s.damaged,
      timeouts: s.timeouts,
      rounds: this.round,
      restarts: this.restarts,
      recoveries: this.recoveries,
      left,
    };
  }

  private canRecover(): boolean {
    return this.canReset() && this.recoveries < (this.opts.resets ?? 3);
  }

  private canReset(): boolean {
    return this.opts.reset !== undefined && this.resetFailed === null;
  }

  /**
   * The caller's reset, bounded. A port that cannot set DTR/RTS (a pty, some adapters:
   * "Inappropriate ioctl for device") is not the end: opening it has already reset a Mega, so the
   * flasher says so once and carries on without resets, as avrdude does; the bootloader is asked
   * before anything is given up. Only a reset that worked restarts the bootloader's byte count
   * (monitor.ts).
   */
  private async resetBoard(): Promise<void> {
    let why: string | null = null;
    try {
      if ((await within(this.clock, RESET_MS, this.opts.reset!())) === TIMED_OUT)
        why = `it did not finish within ${RESET_MS / 1000} s`;
    } catch (e) {
      why = e instanceof Error ? e.message : String(e);
    }
    this.client.throwIfEnded();
    if (why === null) {
      this.client.boardReset();
      return;
    }
    this.resetFailed = why;
    this.opts.onNotice?.(
      `The port cannot reset the board (${why}); carrying on without resets, since opening the port resets a Mega.`,
    );
  }

  private progress(phase: FlashPhase, done: number): void {
    this.opts.onProgress?.({ phase, done, total: this.image.length, round: this.round });
  }

  /** Reset (when possible), sync, identify. */
  private async connect(first: boolean): Promise<void> {
    this.progress('sync', 0);
    let resets = 0;
    let name: string | null = null;
    for (let i = 0; i < 2 && name === null; i++) {
      if (i > 0 && !this.canReset()) break;
      if (this.canReset()) {
        await this.resetBoard();
        if (this.resetFailed === null) resets++;
      }
      name = await this.sync();
    }
    if (name === null) {
      if (first) {
        const tries = resets ? ` after ${resets} reset${resets > 1 ? 's' : ''}` : '';
        const noReset =
          this.resetFailed !== null
            ? ` The port could not reset the board (${this.resetFailed}): press the board's reset button and install again straight away (the bootloader listens for about a second after a reset).`
            : '';
        throw new Fail({
          kind: 'no-bootloader',
          message:
            `No bootloader answered on this port${tries}. Is it an Arduino Mega 2560 (or a clone), and the right port? ` +
            'A board whose bootloader was replaced or erased (programmed with an ISP programmer) cannot be flashed from the page.' +
            noReset,
        });
      }
      throw new ClientError('no-answer', 'the bootloader did not answer after a reset');
    }
    this.bootloader = name;
    this.addressPage = null;
    await this.identify();
  }

  /** Sign-on until answered or the window closes; the name, or null. */
  private async sync(): Promise<string | null> {
    const end = this.clock.now() + (this.opts.syncWindowMs ?? 1000);
    while (this.clock.now() < end) {
      const r = await this.client.exchange(cmd.signOn());
      // An answer is a status and a name: anything shorter is not a bootloader's sign-on.
      const name = r.kind === 'answer' ? cmd.signOnName(r.body) : null;
      if (name !== null) {
        this.client.synced();
        this.heard();
        return name;
      }
    }
    return null;
  }

  private heard(): void {
    this.heardAt = this.clock.now();
  }

  /** Checks an answer's status; a refusal ends the flash. */
  private ok(answer: Uint8Array, what: string, allowFailed = false): Uint8Array {
    this.heard();
    const status = answer[1];
    if (status === cmd.STATUS.OK || (allowFailed && status === cmd.STATUS.FAILED)) return answer;
    throw new Fail({
      kind: 'refused',
      message: `The bootloader refused ${what} (status 0x${(status ?? 0).toString(16).toUpperCase()}). ${BOOTLOADER_INTACT}.`,
    });
  }

  private async identify(): Promise<void> {
    const major = this.ok(
      await this.client.command(cmd.getParameter(cmd.PARAM.SW_MAJOR)),
      'a version query',
    )[2];
    const minor = this.ok(
      await this.client.command(cmd.getParameter(cmd.PARAM.SW_MINOR)),
      'a version query',
    )[2];
    this.bootloader += ` ${major ?? 0}.${String(minor ?? 0).padStart(2, '0')}`;
    this.ok(await this.client.command(cmd.enterProgmode()), 'programming mode');
    const sig: number[] = [];
    for (let i = 0; i < 3; i++) {
      sig.push(this.ok(await this.client.command(cmd.readSignature(i)), 'a signature read')[2]!);
    }
    this.signature = sig;
    if (!sameSignature(sig, this.chip.signature)) {
      throw new Fail({
        kind: 'wrong-chip',
        message: `This board is ${describeSignature(sig)}: Arm3R needs a Mega 2560 (${this.chip.name}). Nothing was written.`,
      });
    }
  }

  /** Sets the bootloader's erase pointer back to page 0 (its chip erase answers FAILED on purpose). */
  private async restartErase(): Promise<void> {
    this.ok(await this.client.command(cmd.chipErase()), 'chip erase', true);
    this.addressPage = null;
  }

  private async loadAddress(page: number): Promise<void> {
    const words = (page * this.chip.pageBytes) / 2;
    this.ok(await this.client.command(cmd.loadAddress(words, this.chip.extendedAddress)), 'an address');
    this.addressPage = page;
  }

  /** One page's command with its load-address, retried as a pair; the answer. */
  private async pageCommand(page: number, body: Uint8Array, workMs: number): Promise<Uint8Array> {
    for (let attempt = 0; attempt < PAGE_ATTEMPTS; attempt++) {
      if (this.clock.now() - this.heardAt > SILENCE_MS) break;
      if (attempt > 0) this.client.stats.resends++;
      if (this.addressPage !== page) await this.loadAddress(page);
      const r: Outcome = await this.client.exchange(body, { workMs });
      if (r.kind === 'answer') {
        this.addressPage = page + 1;
        return r.body;
      }
      this.addressPage = null;
    }
    throw new ClientError('no-answer', `no answer at page ${page + 1}`);
  }

  /**
   * Writes every page; false when the client had to send filler meanwhile: the bootloader then
   * read a message longer than its buffer, which overwrites the variables beside it (its erase
   * pointer among them, seen in avr8js), so the pages from there on cannot be trusted.
   */
  private async writeAll(): Promise<boolean> {
    this.step = 'write';
    const size = this.chip.pageBytes;
    const filler = this.client.stats.filler;
    for (let p = 0; p < this.pages; p++) {
      this.page = p;
      const data = this.image.subarray(p * size, (p + 1) * size);
      this.ok(await this.pageCommand(p, cmd.programFlash(data), PAGE_WORK_MS), `to write page ${p + 1}`);
      if (this.client.stats.filler !== filler) return false;
      this.progress('write', (p + 1) * size);
    }
    return true;
  }

  /** Reads every page back; the first address that differs, or null. */
  private async verifyAll(): Promise<number | null> {
    this.step = 'verify';
    const size = this.chip.pageBytes;
    this.progress('verify', 0);
    for (let p = 0; p < this.pages; p++) {
      this.page = p;
      const want = this.image.subarray(p * size, (p + 1) * size);
      // Two bit errors in one message can cancel in the XOR checksum: a page that differs is read
      // again, and is wrong only if no read of it matches.
      let bad = -1;
      for (let k = 0; k < CONFIRM_READS; k++) {
        bad = firstDifference(await this.readPage(p), want);
        if (bad < 0) break;
      }
      if (bad >= 0) return p * size + bad;
      this.progress('verify', (p + 1) * size);
    }
    return null;
  }

  private async readPage(p: number): Promise<Uint8Array> {
    const size = this.chip.pageBytes;
    for (let i = 0; i < 5; i++) {
      const a = this.ok(await this.pageCommand(p, cmd.readFlash(size), 0), `to read page ${p + 1}`);
      // A well-formed answer of the wrong length is a damaged one that passed the XOR checksum.
      if (a.length === size + 3 && a[size + 2] === cmd.STATUS.OK) return a.subarray(2, 2 + size);
      this.addressPage = null;
    }
    throw new ClientError('no-answer', `page ${p + 1} read back with the wrong length five times`);
  }

  private async leave(): Promise<boolean> {
    try {
      const r = await this.client.exchange(cmd.leaveProgmode());
      return r.kind === 'answer' && r.body[1] === cmd.STATUS.OK;
    } catch (e) {
      // Unplugged after a verified write: the program is on the board; say so, not an error.
      if (e instanceof ClientError && e.kind === 'closed') return false;
      throw e;
    }
  }

  /** A ClientError (unplugged, cancelled, silent) as the user reads it, for where it happened. */
  clientFailure(e: ClientError): FlashFailure {
    const where = whereItStopped(this.step, this.page, this.pages);
    switch (e.kind) {
      case 'closed':
        return {
          kind: 'unplugged',
          message: `The port closed (${e.message}) ${where}. ${BOOTLOADER_INTACT}: plug the board back in and install again.`,
        };
      case 'aborted':
        return {
          kind: 'cancelled',
          message:
            this.step === 'start'
              ? 'Cancelled before anything was written: the board is unchanged.'
              : `Cancelled ${where}. ${BOOTLOADER_INTACT}.`,
        };
      case 'stalled':
        return {
          kind: 'stalled',
          message: `The port stopped taking bytes (${e.message}) ${where}. ${BOOTLOADER_INTACT}: unplug the board, plug it back in and install again.`,
        };
      case 'no-answer':
        return {
          kind: 'no-answer',
          message:
            `The bootloader stopped answering ${where}${this.recoveries ? ` (after ${this.recoveries} resets)` : ''}. ` +
            `${BOOTLOADER_INTACT}: check the cable, press the board's reset button or replug it, and install again.`,
        };
    }
  }
}
