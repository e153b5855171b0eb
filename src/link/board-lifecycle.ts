/**
 * The board's lifecycle as a protocol session sees it: its banner, the probe when none comes, what
 * it said about itself (sizes, limits), and the host's reset with the bootloader's wait.
 *
 * - **Banner**: opening resets the board, whose firmware announces itself with
 *   `Arm3R <version> proto:<p> caps:...`. If none comes within `bannerTimeoutMs` (a board that did
 *   not reset), the session asks with `$I` once, then fails with a message saying what was (or was
 *   not) heard. A different protocol number is refused.
 * - **Sizes and limits**: the banner's `rx=` and `queue=` (bounded by the uint8 the firmware
 *   reports them in), and the joint limits its `$L` gave (setJointLimits): what its reports are
 *   checked against (`bounds`).
 * - **The bootloader's wait**: after a reset a Mega 2560's bootloader listens for a programmer
 *   for about 0.83 s before it starts the firmware, and any byte in that time keeps it there
 *   (BOOT_WAIT_MS). So when the host resets the board itself (`expectReset`) the session writes
 *   nothing until the banner; no banner within `bannerTimeoutMs`, it asks with `$I` once, and
 *   after `probeTimeoutMs` more the board is given up.
 */
import type { Clock, TimerHandle } from '../clock';
import {
  PROTOCOL_VERSION,
  QUEUE_SLOTS,
  RX_BUFFER_BYTES,
  WIRE_RANGE,
  capSize,
  commandBody,
  info,
  parseBanner,
  type Banner,
  type BoardBounds,
  type Reply,
} from '../protocol';
import { LinkError } from './link-error';

/** `$I`: the probe, and the first numbered line after a banner. */
export const INFO = commandBody(info());

export interface LifecycleOptions {
  readonly bannerTimeoutMs: number;
  readonly probeTimeoutMs: number;
}

export interface LifecycleDeps {
  readonly clock: Clock;
  /** Writes raw text; `evenResetting` while the host's reset waits for the banner (the probe). */
  write(text: string, evenResetting?: boolean): void;
  /** Gives the board up with `reason` (the session's abandon). */
  abandon(reason: string): void;
  /** Has the session closed? */
  closed(): boolean;
}

export class BoardLifecycle {
  private banner_: Banner | null = null;
  private rxSize = RX_BUFFER_BYTES;
  private queueSize_ = QUEUE_SLOTS;
  /** The board's joint limits (`$L`), once the connection has them (setJointLimits). */
  private jointLimits: readonly { readonly min: number; readonly max: number }[] | null = null;
  private earlyBanner: Banner | null = null;
  private bannerWaiter: ((b: Banner | null) => void) | null = null;
  /** What came before the banner (for the 'no-banner' message). */
  private readonly heard: string[] = [];
  /** The host reset the board (expectReset) and its banner has not come yet. */
  private resetWait: { timer: TimerHandle; probed: boolean } | null = null;

  constructor(
    private readonly opts: LifecycleOptions,
    private readonly deps: LifecycleDeps,
  ) {}

  get banner(): Banner | null {
    return this.banner_;
  }

  get queueSize(): number {
    return this.queueSize_;
  }

  get rxBytes(): number {
    return this.rxSize;
  }

  /** True between expectReset and the board's banner. */
  get resetting(): boolean {
    return this.resetWait !== null;
  }

  setJointLimits(limits: readonly { readonly min: number; readonly max: number }[] | null): void {
    this.jointLimits = limits ? limits.map((l) => ({ min: l.min, max: l.max })) : null;
  }

  /** What the board's reports are checked against. */
  bounds(): BoardBounds {
    return { queue: this.queueSize_, rx: this.rxSize, limits: this.jointLimits };
  }

  /** A line before the session is ready: a banner (also as `[INFO:...]`, the `$I` answer) or heard. */
  hear(line: string, r: Reply): void {
    const b = r.kind === 'banner' ? r : r.kind === 'data' && r.tag === 'INFO' ? parseBanner(r.text) : null;
    if (!b) {
      this.heard.push(line);
      return;
    }
    if (this.bannerWaiter) this.bannerWaiter(b);
    else this.earlyBanner = b;
  }

  /** A line dropped for its CRC before the session is ready: heard, for the message. */
  heardCorrupt(line: string): void {
    this.heard.push(line);
  }

  /**
   * Waits for the banner, asks with `$I` once if none comes, checks the protocol and adopts its
   * sizes; rejects with LinkError('no-banner' | 'protocol' | 'closed'). `failPending` is called
   * before a 'no-banner' rejection.
   */
  async awaitBanner(closeReason: () => string | null, failPending: (e: LinkError) => void): Promise<Banner> {
    let banner = await this.waitBanner(this.opts.bannerTimeoutMs);
    if (!banner && !this.deps.closed()) {
      // A board that did not reset on open (or a banner lost to noise): ask.
      this.deps.write(`\n${INFO}\n`);
      banner = await this.waitBanner(this.opts.probeTimeoutMs);
    }
    if (this.deps.closed()) throw new LinkError('closed', closeReason() ?? 'the link closed');
    if (!banner) {
      const total = ((this.opts.bannerTimeoutMs + this.opts.probeTimeoutMs) / 1000).toFixed(1);
      const heard = this.heard.filter((l) => l.trim()).slice(0, 2);
      const what = heard.length
        ? `it sent “${heard.join(' / ').slice(0, 80)}”, which is not the Arm3R firmware (or the baud rate is not 115200)`
        : 'nothing was received';
      failPending(new LinkError('no-banner', 'no banner'));
      throw new LinkError(
        'no-banner',
        `The board did not announce itself within ${total} s: ${what}. ` +
          'If it is a Mega 2560 without the Arm3R firmware (new, or running another sketch), install the firmware; else check that no other program (the Arduino IDE’s Serial Monitor) holds the port, then connect again.',
        { heard },
      );
    }
    if (banner.protocol !== PROTOCOL_VERSION) {
      throw new LinkError(
        'protocol',
        `The board runs ${banner.name} ${banner.version} speaking protocol ${banner.protocol}; this page speaks protocol ${PROTOCOL_VERSION}. ` +
          (banner.protocol < PROTOCOL_VERSION
            ? 'Its firmware is older than this page: update it (install the firmware this page ships).'
            : 'This page is older than the board’s firmware: open the Arm3R page that came with that firmware.'),
        { banner },
      );
    }
    this.adopt(banner);
    return banner;
  }

  /**
   * The board reset (its banner, or null when it was lost): its sizes are adopted, its limits
   * forgotten (settings not saved are gone; the connection asks again). Returns whether the host
   * reset it (expectReset).
   */
  reset(banner: Banner | null): boolean {
    const expected = this.resetWait !== null;
    if (this.resetWait) this.deps.clock.clearTimeout(this.resetWait.timer);
    this.resetWait = null;
    if (banner) this.adopt(banner);
    this.jointLimits = null;
    return expected;
  }

  /**
   * The host is about to reset the board: nothing is written until its banner (see the header);
   * no banner in time, the `$I` probe, then the board is given up. False when already waiting.
   */
  expectReset(): boolean {
    if (this.resetWait) return false;
    this.jointLimits = null;
    const wait = { timer: null as TimerHandle, probed: false };
    this.resetWait = wait;
    const overdue = () => {
      if (this.resetWait !== wait) return;
      if (!wait.probed) {
        wait.probed = true;
        this.deps.write(`\n${INFO}\n`, true);
        wait.timer = this.deps.clock.setTimeout(overdue, this.opts.probeTimeoutMs);
        return;
      }
      this.resetWait = null;
      const total = ((this.opts.bannerTimeoutMs + this.opts.probeTimeoutMs) / 1000).toFixed(1);
      this.deps.abandon(
        `the board did not start again after the reset: no Arm3R banner within ${total} s (an empty board, or one running another program). Install the Arm3R firmware, or check the cable and connect again`,
      );
    };
    wait.timer = this.deps.clock.setTimeout(overdue, this.opts.bannerTimeoutMs);
    return true;
  }

  /** The session ends: no timer left, a banner wait ends with none. */
  shutdown(): void {
    if (this.resetWait) this.deps.clock.clearTimeout(this.resetWait.timer);
    this.resetWait = null;
    this.bannerWaiter?.(null);
  }

  private adopt(banner: Banner): void {
    this.banner_ = banner;
    // The firmware reports free receive bytes as a uint8, so its buffer is at most 255 bytes.
    this.rxSize = capSize(banner, 'rx', 32, WIRE_RANGE.u8[1]) ?? RX_BUFFER_BYTES;
    // Free slots are a uint8 too.
    this.queueSize_ = capSize(banner, 'queue', 1, WIRE_RANGE.u8[1]) ?? QUEUE_SLOTS;
  }

  private waitBanner(ms: number): Promise<Banner | null> {
    const early = this.earlyBanner;
    this.earlyBanner = null;
    if (early) return Promise.resolve(early);
    return new Promise((resolve) => {
      const t = this.deps.clock.setTimeout(() => {
        this.bannerWaiter = null;
        resolve(null);
      }, ms);
      this.bannerWaiter = (b) => {
        this.deps.clock.clearTimeout(t);
        this.bannerWaiter = null;
        resolve(b);
      };
      if (this.deps.closed()) {
        this.deps.clock.clearTimeout(t);
        resolve(null);
      }
    });
  }
}
