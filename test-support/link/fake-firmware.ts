/**
 * A scripted fake of the Arm3R firmware (docs/protocol.md), for tests of the host side: the
 * Node tests of src/link drive it directly, and the Playwright mock of `navigator.serial`
 * (e2e/serial/mock-serial.ts) injects it into the page. It models what surfaces host bugs:
 *
 * - the boot banner a little after power-on (`bannerDelayMs`), again after `reset()`;
 * - the wire: bytes from the host arrive at 115200 baud (11.52 bytes/ms), not all at once;
 * - a 128-byte receive buffer that **drops** bytes past its size (the line then gets `error:5`);
 * - a 32-slot setpoint queue executed in 20 ms frames; a motion line that finds it full waits,
 *   unanswered, in the receive buffer (so a host that does not count bytes overruns it);
 * - line numbers + CRC-16 (error:1..6 resend class, 20+ command class), real-time bytes at a line
 *   start, the 1000 ms watchdog during a stream, stop/alarm latching, and the cancel byte (0x18:
 *   the queue dropped, the lines received before it refused with error:30, Idle, a status report).
 *
 * It is one self-contained function (no imports, no module-level helpers) so that its source
 * text can be shipped into a browser page with Function.prototype.toString. Time is given by
 * the caller: call `advance(nowMs)` often (every few ms).
 */

export interface FakeFirmwareOptions {
  /** Time from power-on (or reset) to the banner, ms (default 300). */
  readonly bannerDelayMs?: number;
  /** Receive buffer size, bytes (default 128). */
  readonly rxSize?: number;
  /** Bytes per ms on the wire from the host (default 11.52 = 115200 baud); Infinity = instant. */
  readonly wireBytesPerMs?: number;
  /** Version in the banner (default 0.1.0). */
  readonly firmwareVersion?: string;
  /** Protocol in the banner (default 1). */
  readonly protocol?: number;
  /**
   * A Mega's bootloader before the firmware (default 0: none modelled): after power-on or a reset
   * it listens this long (the real one: 835 ms) before starting the firmware, whose banner then
   * comes `bannerDelayMs` later. A byte from the host in that time keeps it in the bootloader
   * until 5 s pass without one, as the real one does.
   */
  readonly bootloaderWaitMs?: number;
  /** What the board runs: the Arm3R firmware (default), nothing (an empty board), or another sketch that prints a line every 500 ms. */
  readonly app?: 'arm3r' | 'none' | 'other';
}

export interface FakeFirmwareStats {
  /** Bytes dropped because the receive buffer was full. */
  dropped: number;
  /** Lines received (complete), lines executed (not duplicates). */
  lines: number;
  executed: number;
  /** Setpoints (S/M/U/D) queued, in order, as [a1, a2, a3, pen]. */
  setpoints: number[][];
  /** Every line received, as text, in order. */
  received: string[];
  /** Bytes the bootloader received (each one kept it listening: see bootloaderWaitMs). */
  bootloaderBytes: number;
  /** Times (ms) the firmware started, after each power-on or reset. */
  starts: number[];
}

export interface FakeFirmware {
  /** Bytes from the host (already on the wire; they arrive at the wire rate). */
  receive(bytes: Uint8Array): void;
  /** Run the firmware up to this time (ms). */
  advance(nowMs: number): void;
  /** The board resets (DTR, brown-out): everything is lost, the banner comes again. */
  reset(nowMs: number): void;
  readonly stats: FakeFirmwareStats;
  /**
   * A hand moves the arm while its servos are off ($E 0): the potentiometers read these joint
   * angles (0.01 deg). Returns false, moving nothing, while the servos are on (they hold the arm).
   */
  moveByHand(f: readonly number[]): boolean;
  /** The state word of the status report, and the commanded angles (0.01 deg). */
  state(): { state: string; c: number[]; queued: number; expected: number; rxUsed: number; cancels: number };
}

export function createFakeFirmware(
  nowMs: number,
  out: (bytes: Uint8Array) => void,
  options: FakeFirmwareOptions = {},
): FakeFirmware {
  const BANNER_DELAY = options.bannerDelayMs ?? 300;
  const RX = options.rxSize ?? 128;
  const RATE = options.wireBytesPerMs ?? 11.52;
  const VERSION = options.firmwareVersion ?? '0.1.0';
  const BOOT_WAIT = options.bootloaderWaitMs ?? 0;
  const APP = options.app ?? 'arm3r';
  const QUEUE = 32;
  const FRAME = 20;
  const LIMITS = [
    [0, 18000, 20000],
    [-12000, 0, 20000],
    [0, 15000, 20000],
  ];
  const CAPS =
    'joints=3,pen,queue=32,rx=' + RX + ',line=80,period=20,frame=20,watchdog=1000,feedback,lcd,eeprom,crc16';
  const BANNER = 'Arm3R ' + VERSION + ' proto:' + (options.protocol ?? 1) + ' caps:' + CAPS;

  const crc = (s: string): string => {
    let c = 0xffff;
    for (let i = 0; i < s.length; i++) {
      c ^= (s.charCodeAt(i) & 0xff) << 8;
      for (let b = 0; b < 8; b++) c = c & 0x8000 ? ((c << 1) ^ 0x1021) & 0xffff : (c << 1) & 0xffff;
    }
    return c.toString(16).toUpperCase().padStart(4, '0');
  };
  const send = (body: string) => {
    const s = body + '*' + crc(body) + '\n';
    const b = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) b[i] = s.charCodeAt(i);
    out(b);
  };

  const stats: FakeFirmwareStats = {
    dropped: 0,
    lines: 0,
    executed: 0,
    setpoints: [],
    received: [],
    bootloaderBytes: 0,
    starts: [],
  };

  // --- state (re-initialised by boot)
  let bootAt = 0;
  let booted = false;
  /** When the bootloader hands over to the firmware (it moves on with every byte it receives). */
  let appAt = 0;
  let started = false;
  let otherAt = 0;
  let wire: number[] = [];
  let wireClock = 0;
  let rx: number[] = [];
  let overflow = false;
  let lineStart = true;
  let expected = 0;
  let numbering = false;
  let state = 'Idle';
  let hold = false;
  let alarm = 0;
  let enabled = 1;
  let pen = 0;
  let period = 20;
  let c = [9000, -9000, 9000];
  // Feedback: the servos follow the command with a lag (about 45 ms), as the potentiometers see it.
  let f = c.slice();
  let queue: { to: number[]; pen: number; ms: number; stream: boolean }[] = [];
  let seg: { from: number[]; to: number[]; ms: number; t: number; stream: boolean } | null = null;
  let frameAt = 0;
  let lastByteAt = 0;
  let now = nowMs;
  /** Bytes at the front of rx received before the last cancel byte. */
  let beforeCancel = 0;
  /** Cancel bytes received (for tests). */
  let cancels = 0;

  const boot = (t: number) => {
    appAt = t + BOOT_WAIT;
    started = false;
    bootAt = appAt;
    booted = false;
    wire = [];
    wireClock = t;
    rx = [];
    overflow = false;
    lineStart = true;
    expected = 0;
    numbering = false;
    state = 'Idle';
    hold = false;
    alarm = 0;
    enabled = 1;
    pen = 0;
    period = 20;
    queue = [];
    seg = null;
    frameAt = t;
    lastByteAt = t;
    beforeCancel = 0;
    f = c.slice();
  };
  boot(nowMs);

  const slotsFree = () => QUEUE - queue.length;
  const streamActive = () => (seg !== null && seg.stream) || queue.some((q) => q.stream);

  const status = () => {
    send(
      '<' +
        state +
        '|C:' +
        c.join(',') +
        '|F:' +
        f.join(',') +
        '|P:' +
        pen +
        '|Q:' +
        slotsFree() +
        '|R:' +
        (RX - rx.length) +
        '|N:' +
        expected +
        '|E:' +
        enabled +
        '|A:' +
        alarm +
        '>',
    );
  };
  const okReply = (n: number | null) =>
    send('ok' + (n !== null ? ' N' + n : '') + ' Q' + slotsFree() + ' R' + (RX - rx.length));
  const errReply = (code: number, n: number | null, text: string) =>
    send('error:' + code + (n !== null ? ' N' + n : '') + ' ' + text);

  const realtime = (ch: number) => {
    if (ch === 0x3f) status();
    else if (ch === 0x21) {
      if (state === 'Run' || state === 'Idle') {
        hold = true;
        if (state === 'Run') state = 'Hold';
        send('[MSG:hold]');
      }
    } else if (ch === 0x7e) {
      if (hold) {
        hold = false;
        if (state === 'Hold') state = seg || queue.length ? 'Run' : 'Idle';
        send('[MSG:resume]');
      }
    } else if (ch === 0x5e) {
      queue = [];
      seg = null;
      hold = false;
      state = 'Stop';
      send('[MSG:stopped, send $X to clear]');
    } else if (ch === 0x18) {
      cancels++;
      beforeCancel = rx.length;
      if (state !== 'Stop' && state !== 'Alarm') {
        queue = [];
        seg = null;
        hold = false;
        state = 'Idle';
        send('[MSG:cancelled]');
      }
      status();
    }
  };

  const isMotion = (body: string) => /^\s*[SMUDsmud](\s|$)/.test(body);

  /** Executes a command; returns null for ok or [code, text] for an error. */
  const execute = (body: string, cancelled: boolean): [number, string] | null => {
    const words = body.trim().split(/\s+/);
    const word = (words[0] ?? '').toUpperCase();
    const args = words.slice(1);
    const ints: number[] = [];
    for (const a of args) {
      if (!/^-?\d+$/.test(a)) return [21, 'bad number'];
      ints.push(parseInt(a, 10));
    }
    const motion = word === 'S' || word === 'M' || word === 'U' || word === 'D';
    if (motion) {
      if (state === 'Stop') return [25, 'stopped, send $X to clear'];
      if (state === 'Alarm') return [26, 'alarm ' + alarm + ', send $X to clear'];
      if (cancelled) return [30, 'cancelled, not queued'];
      if (!enabled) return [28, 'servos off, send $E 1'];
    }
    const last = () => (queue.length ? queue[queue.length - 1]!.to : seg ? seg.to : c);
    const checkJoints = (a: number[]): [number, string] | null => {
      for (let j = 0; j < 3; j++) {
        const [lo, hi] = LIMITS[j]!;
        if (a[j]! < lo! || a[j]! > hi!)
          return [24, 'joint ' + (j + 1) + ' angle ' + a[j] + ' outside ' + lo + '..' + hi];
      }
      return null;
    };
    const start = () => {
      if (state === 'Idle') state = hold ? 'Hold' : 'Run';
    };
    switch (word) {
      case 'S': {
        if (ints.length < 4 || ints.length > 5) return [22, 'wrong number of fields'];
        const p = ints[3]!;
        if (p !== 0 && p !== 1) return [23, 'pen ' + p + ' outside 0..1'];
        const ms = ints.length === 5 ? ints[4]! : period;
        if (ms < 1 || ms > 60000) return [23, 'ms ' + ms + ' outside 1..60000'];
        const e = checkJoints(ints);
        if (e) return e;
        queue.push({ to: ints.slice(0, 3), pen: p, ms, stream: true });
        stats.setpoints.push([...ints.slice(0, 3), p]);
        start();
        return null;
      }
      case 'M': {
        if (ints.length < 3 || ints.length > 4) return [22, 'wrong number of fields'];
        const sp = ints.length === 4 ? ints[3]! : 6000;
        if (sp < 1000 || sp > 20000) return [23, 'speed ' + sp + ' outside 1000..20000'];
        const e = checkJoints(ints);
        if (e) return e;
        const from = last();
        const d = Math.max(...[0, 1, 2].map((j) => Math.abs(ints[j]! - from[j]!)));
        queue.push({
          to: ints.slice(0, 3),
          pen,
          ms: Math.max(1, Math.round((d / sp) * 1000)),
          stream: false,
        });
        stats.setpoints.push([...ints.slice(0, 3), pen]);
        start();
        return null;
      }
      case 'U':
      case 'D': {
        if (ints.length) return [22, 'wrong number of fields'];
        const p = word === 'D' ? 1 : 0;
        queue.push({ to: last().slice(), pen: p, ms: 250, stream: false });
        stats.setpoints.push([...last(), p]);
        start();
        return null;
      }
      case '$P':
        if (ints.length === 0) {
          send('[PERIOD:' + period + ']');
          return null;
        }
        if (ints.length !== 1) return [22, 'wrong number of fields'];
        if (ints[0]! < 5 || ints[0]! > 1000) return [23, 'period ' + ints[0] + ' outside 5..1000'];
        // A setting, as in the real firmware: only with the queue empty (a pen move is queued too).
        if (state !== 'Idle') return [27, 'busy, wait until idle'];
        period = ints[0]!;
        return null;
      case '$E':
        if (ints.length !== 1) return [22, 'wrong number of fields'];
        if (ints[0] !== 0 && ints[0] !== 1) return [23, 'on ' + ints[0] + ' outside 0..1'];
        // Servos on again start from where the pots are (the firmware's soft start).
        if (ints[0] === 1 && !enabled) c = f.slice();
        enabled = ints[0]!;
        if (!enabled) {
          queue = [];
          seg = null;
          if (state === 'Run') state = 'Idle';
        }
        send(enabled ? '[MSG:servos on]' : '[MSG:servos off]');
        return null;
      case '$X':
        queue = [];
        seg = null;
        alarm = 0;
        hold = false;
        state = 'Idle';
        send('[MSG:cleared]');
        return null;
      case '$I':
        send('[INFO:' + BANNER + ']');
        send('[LOOP:35 412]');
        return null;
      case '$L':
        if (ints.length === 0) {
          LIMITS.forEach((l, j) => send('[LIM:' + (j + 1) + ' ' + l.join(' ') + ']'));
          return null;
        }
        if (state !== 'Idle') return [27, 'busy, wait until idle'];
        if (ints.length !== 4) return [22, 'wrong number of fields'];
        LIMITS[ints[0]! - 1] = ints.slice(1);
        return null;
      case '$C':
        if (ints.length === 0) {
          send('[CAL:1 9000 1 1000 1500]');
          send('[CAL:2 -9000 -1 1000 1500]');
          send('[CAL:3 9000 1 1000 1500]');
          send('[CAL:4 1200 1800 250]');
          return null;
        }
        if (state !== 'Idle') return [27, 'busy, wait until idle'];
        if (ints.length !== 5 && !(ints[0] === 4 && ints.length === 4)) return [22, 'wrong number of fields'];
        return null;
      case '$S':
        if (state !== 'Idle') return [27, 'busy, wait until idle'];
        send('[MSG:settings saved]');
        return null;
      case '$R':
        if (state !== 'Idle') return [27, 'busy, wait until idle'];
        send('[MSG:defaults restored (not saved)]');
        return null;
      case '$':
        send('[HELP:S M U D $P $E $X $I $C $T $F $L $S $R ? ! ~ ^ 0x18]');
        return null;
      default:
        return [20, 'unknown command'];
    }
  };

  /** Handles one complete line from the receive buffer; false = blocked (queue full), keep it. */
  const handleLine = (line: string, lost: boolean, cancelled: boolean): boolean => {
    if (line.length === 0 && !lost) return true;
    const nExp = () => (numbering ? expected : null);
    if (lost) {
      stats.lines++;
      stats.received.push(line);
      errReply(5, nExp(), 'receive buffer overflow');
      return true;
    }
    if (line.length > 80) {
      stats.lines++;
      stats.received.push(line);
      errReply(4, nExp(), 'line too long');
      return true;
    }
    for (let i = 0; i < line.length; i++) {
      const k = line.charCodeAt(i);
      if (k < 0x20 || k > 0x7e) {
        stats.lines++;
        stats.received.push(line);
        errReply(6, nExp(), 'bad character');
        return true;
      }
    }
    let body = line;
    let n: number | null = null;
    const star = line.lastIndexOf('*');
    const numbered = /^[Nn]\d/.test(line);
    if (star >= 0) {
      const sum = line.slice(star + 1);
      if (!/^[0-9A-F]{4}$/.test(sum)) {
        stats.lines++;
        stats.received.push(line);
        errReply(2, nExp(), 'checksum missing');
        return true;
      }
      if (crc(line.slice(0, star)) !== sum) {
        stats.lines++;
        stats.received.push(line);
        errReply(1, nExp(), 'bad checksum');
        return true;
      }
      body = line.slice(0, star);
    } else if (numbered) {
      stats.lines++;
      stats.received.push(line);
      errReply(2, nExp(), 'checksum missing');
      return true;
    }
    const m = /^[Nn](\d{1,9}) (.*)$/.exec(body);
    if (m) {
      n = parseInt(m[1]!, 10);
      body = m[2]!;
    }
    // Would it execute now? A motion line that finds the queue full waits.
    const willExecute = n === null || n === 0 || n === expected;
    if (
      willExecute &&
      isMotion(body) &&
      slotsFree() === 0 &&
      !cancelled &&
      state !== 'Stop' &&
      state !== 'Alarm'
    )
      return false;
    stats.lines++;
    stats.received.push(line);
    if (n !== null) {
      numbering = true;
      if (n !== 0 && n < expected) {
        okReply(n);
        return true;
      }
      if (n !== 0 && n > expected) {
        errReply(3, expected, 'line number ' + n + ', expected ' + expected);
        return true;
      }
      expected = n + 1;
    }
    stats.executed++;
    const e = execute(body, cancelled);
    if (e) errReply(e[0], n, e[1]);
    else okReply(n);
    return true;
  };

  const pump = () => {
    for (;;) {
      let end = -1;
      for (let i = 0; i < rx.length; i++)
        if (rx[i] === 10 || rx[i] === 13) {
          end = i;
          break;
        }
      if (end < 0) return;
      let line = '';
      for (let i = 0; i < end; i++) line += String.fromCharCode(rx[i]!);
      const lost = overflow;
      const cancelled = end < beforeCancel;
      const taken = rx.splice(0, end + 1);
      if (!handleLine(line, lost, cancelled)) {
        rx.unshift(...taken);
        return;
      }
      beforeCancel = Math.max(0, beforeCancel - taken.length);
      overflow = false;
    }
  };

  const byteIn = (b: number) => {
    lastByteAt = now;
    if (lineStart && (b === 0x3f || b === 0x21 || b === 0x7e || b === 0x5e || b === 0x18)) {
      realtime(b);
      return;
    }
    if (rx.length >= RX) {
      stats.dropped++;
      overflow = true;
      return;
    }
    rx.push(b);
    lineStart = b === 10 || b === 13;
  };

  const frame = () => {
    if (state === 'Run' && !hold) {
      let dt = FRAME;
      for (;;) {
        if (!seg) {
          const next = queue.shift();
          if (!next) break;
          pen = next.pen;
          seg = { from: c.slice(), to: next.to, ms: next.ms, t: 0, stream: next.stream };
        }
        const step = Math.min(dt, seg.ms - seg.t);
        seg.t += step;
        dt -= step;
        const u = seg.t / seg.ms;
        c = seg.from.map((v, j) => Math.round(v + (seg!.to[j]! - v) * u));
        if (seg.t >= seg.ms) {
          c = seg.to.slice();
          seg = null;
          continue;
        }
        if (dt <= 0) break;
      }
      if (!seg && queue.length === 0) state = 'Idle';
    }
    // Limp servos follow nothing: the pots read wherever a hand left the arm.
    if (enabled) f = f.map((v, j) => (Math.abs(c[j]! - v) <= 1 ? c[j]! : Math.round(v + (c[j]! - v) * 0.35)));
    if (streamActive() && now - lastByteAt > 1000 && state !== 'Stop' && state !== 'Alarm') {
      queue = [];
      seg = null;
      alarm = 1;
      state = 'Alarm';
      send('ALARM:1 host silent');
    }
  };

  return {
    stats,
    receive(bytes) {
      for (const b of bytes) wire.push(b);
    },
    advance(t) {
      while (now < t) {
        const step = Math.min(t - now, 1);
        now += step;
        if (!started) {
          // In the bootloader: every byte keeps it listening, 5 s from the last one.
          if (wire.length && BOOT_WAIT > 0) {
            stats.bootloaderBytes += wire.length;
            wire = [];
            appAt = Math.max(appAt, now + 5000);
            bootAt = appAt;
          }
          wireClock = now;
          frameAt = now;
          if (now < appAt) continue;
          started = true;
          stats.starts.push(now);
          otherAt = now;
        }
        if (APP !== 'arm3r') {
          wire = [];
          if (APP === 'other' && now - otherAt >= 500) {
            otherAt = now;
            out(Uint8Array.from('Hello from my sketch\r\n', (ch) => ch.charCodeAt(0)));
          }
          continue;
        }
        if (!booted && now - bootAt >= BANNER_DELAY) {
          booted = true;
          send(BANNER);
          send('[MSG:settings loaded]');
        }
        if (booted) {
          const due = RATE === Infinity ? wire.length : Math.floor((now - wireClock) * RATE);
          const k = Math.min(due, wire.length);
          if (k > 0) {
            const chunk = wire.splice(0, k);
            wireClock += RATE === Infinity ? 0 : k / RATE;
            for (const b of chunk) byteIn(b);
            pump();
          }
          if (wire.length === 0) wireClock = now;
          while (now - frameAt >= FRAME) {
            frameAt += FRAME;
            frame();
            pump();
          }
        } else {
          wire = [];
          wireClock = now;
          frameAt = now;
        }
      }
    },
    reset(t) {
      now = t;
      boot(t);
    },
    moveByHand(to) {
      if (enabled) return false;
      f = to.slice(0, 3).map((v) => Math.round(v));
      return true;
    },
    state: () => ({
      state,
      c: c.slice(),
      queued: queue.length + (seg ? 1 : 0),
      expected,
      rxUsed: rx.length,
      cancels,
    }),
  };
}
