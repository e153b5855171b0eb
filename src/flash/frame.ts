/**
 * STK500v2 message framing (Atmel AVR068, section 3), as the Mega 2560's bootloader speaks it:
 *
 *   0x1B  SEQ  SIZE_HI  SIZE_LO  0x0E  BODY[SIZE]  CHECKSUM
 *
 * SEQ is the host's sequence number (the answer carries the same one), SIZE the body's length
 * (big-endian), 0x0E the token, CHECKSUM the XOR of every byte before it (start byte included).
 * The body's first byte is the command (its answer repeats it); the second of an answer is the
 * status. docs/flashing.md has the layout of every command and docs/flashing-vectors.txt frames
 * to test against.
 *
 * The decoder is a byte-at-a-time state machine, like the bootloader's own receiver: it skips
 * bytes until a start byte, and a header that cannot be a message (a size of 0 or above
 * `MAX_BODY`, a wrong token) sends it back to looking for a start byte. So it runs in linear time
 * and holds at most one body.
 */

export const MESSAGE_START = 0x1b;
export const TOKEN = 0x0e;
/** The largest body the bootloader can hold (its message buffer is 285 bytes). */
export const MAX_BODY = 285;
/** Framing around a body: start, sequence, two size bytes, token, checksum. */
export const FRAME_OVERHEAD = 6;

/** Frames `body` with sequence number `seq` (0..255). */
export function encodeFrame(seq: number, body: Uint8Array): Uint8Array {
  if (!Number.isInteger(seq) || seq < 0 || seq > 255) {
    throw new RangeError(`an STK500v2 sequence number is 0..255, got ${seq}`);
  }
  if (body.length < 1 || body.length > MAX_BODY) {
    throw new RangeError(`an STK500v2 body is 1..${MAX_BODY} bytes, got ${body.length}`);
  }
  const out = new Uint8Array(body.length + FRAME_OVERHEAD);
  out[0] = MESSAGE_START;
  out[1] = seq;
  out[2] = body.length >> 8;
  out[3] = body.length & 0xff;
  out[4] = TOKEN;
  out.set(body, 5);
  let x = 0;
  for (let i = 0; i < out.length - 1; i++) x ^= out[i]!;
  out[out.length - 1] = x;
  return out;
}

export interface Frame {
  readonly seq: number;
  readonly body: Uint8Array;
}

/** What the decoder found: a whole message, or one whose checksum did not match (damaged). */
export type DecodeEvent =
  | { readonly kind: 'frame'; readonly frame: Frame }
  | { readonly kind: 'bad-checksum'; readonly seq: number; readonly size: number };

/** The decoder's states: where in a message the next byte falls. */
const State = { Start: 0, Seq: 1, SizeHi: 2, SizeLo: 3, Token: 4, Body: 5, Check: 6 } as const;
type State = (typeof State)[keyof typeof State];

export class FrameDecoder {
  private state: State = State.Start;
  private seq = 0;
  private size = 0;
  private body = new Uint8Array(MAX_BODY);
  private got = 0;
  private xor = 0;

  /** Whether a message has started and not yet ended (its bytes are still arriving). */
  get inFrame(): boolean {
    return this.state !== State.Start;
  }

  /** Bytes still to come of the message under way (0 when none is). */
  get remaining(): number {
    switch (this.state) {
      case State.Start:
        return 0;
      case State.Body:
        return this.size - this.got + 1;
      case State.Check:
        return 1;
      case State.Token:
        return this.size + 2;
      default:
        // Earlier in the header: at least the rest of it, one body byte and the checksum.
        return 7 - this.state;
    }
  }

  /** Forgets a partial message (before a resend, so a damaged one cannot swallow the answer). */
  reset(): void {
    this.state = State.Start;
  }

  push(bytes: Uint8Array): DecodeEvent[] {
    const events: DecodeEvent[] = [];
    for (const b of bytes) {
      const e = this.step(b);
      if (e) events.push(e);
    }
    return events;
  }

  private step(b: number): DecodeEvent | null {
    switch (this.state) {
      case State.Start:
        if (b === MESSAGE_START) {
          this.state = State.Seq;
          this.xor = b;
        }
        return null;
      case State.Seq:
        this.seq = b;
        this.xor ^= b;
        this.state = State.SizeHi;
        return null;
      case State.SizeHi:
        this.size = b << 8;
        this.xor ^= b;
        this.state = State.SizeLo;
        return null;
      case State.SizeLo:
        this.size |= b;
        this.xor ^= b;
        this.state = this.size >= 1 && this.size <= MAX_BODY ? State.Token : State.Start;
        return null;
      case State.Token:
        this.xor ^= b;
        this.got = 0;
        this.state = b === TOKEN ? State.Body : State.Start;
        return null;
      case State.Body:
        this.body[this.got++] = b;
        this.xor ^= b;
        if (this.got === this.size) this.state = State.Check;
        return null;
      case State.Check: {
        this.state = State.Start;
        if (b !== this.xor) return { kind: 'bad-checksum', seq: this.seq, size: this.size };
        return { kind: 'frame', frame: { seq: this.seq, body: this.body.slice(0, this.size) } };
      }
    }
  }
}
