/**
 * The host end of USART0: the USB-serial link as the firmware sees it, paced like the wire.
 *
 * Host to board: bytes leave the host's queue one byte time apart at the host's baud rate
 * (10 bits a byte: start, 8 data, stop; 115200 baud is 86.8 us, 11,520 bytes/s) and arrive in
 * UDR0 when their stop bit ends. The receiver holds two bytes as the chip does (UDR0 and one
 * behind it); a byte that arrives with both full is lost and counted as an overrun. A byte that
 * arrives while the firmware has the receiver off (RXEN0 clear: still booting, or never enabled)
 * is lost too, as on a board, and counted.
 *
 * Board to host: a byte written to UDR0 reaches the host when its stop bit ends, one character
 * time (at the firmware's baud) later; avr8js models the transmitter's UDRE/TXC timing.
 */
import type { AVRUSART, CPU } from 'avr8js';
import { megaUsart0 } from './mega2560';

export interface UartStats {
  /** Bytes the host has queued, sent (delivered into UDR0) and lost. */
  readonly queued: number;
  readonly delivered: number;
  readonly overruns: number;
  readonly droppedReceiverOff: number;
  /** Bytes the firmware has sent to the host. */
  readonly received: number;
}

export type ByteListener = (byte: number, cycle: number) => void;
export type LineListener = (line: string, cycle: number) => void;

const UCSRA_RXC = 0x80;
const UCSRA_TXC = 0x40;
const UCSRA_UDRE = 0x20;
/** UCSR0A's flags the hardware sets (FE0, DOR0, UPE0 and the three status flags). */
const UCSRA_READ_ONLY = UCSRA_RXC | UCSRA_UDRE | 0x10 | 0x08 | 0x04;
const UCSRA_U2X = 0x02;
const UCSRB_RXEN = 0x10;

export class UartBridge {
  /** Host-to-board bytes not yet on the wire. */
  private queue: number[] = [];
  private head = 0;
  private cpu: CPU | null = null;
  private usart: AVRUSART | null = null;
  /** Absolute cycle (see `now`) at which the host's transmitter is free again. */
  private wireFree = 0;
  private scheduled = false;
  /** The byte behind UDR0 in the receiver's two-byte buffer. */
  private second: number | null = null;
  private byteListeners: ByteListener[] = [];
  private lineListeners: LineListener[] = [];
  private line = '';
  private s = { queued: 0, delivered: 0, overruns: 0, droppedReceiverOff: 0, received: 0 };

  /**
   * @param freqHz the CPU clock
   * @param hostBaud the host's baud rate (the firmware's own is whatever it sets in UBRR0)
   * @param now absolute cycle count (continuous across board resets)
   */
  constructor(
    private readonly freqHz: number,
    public hostBaud: number,
    private readonly now: () => number,
  ) {}

  get stats(): UartStats {
    return { ...this.s };
  }

  /** Cycles one 10-bit character takes at the host's baud rate. */
  get hostCyclesPerByte(): number {
    return (10 * this.freqHz) / this.hostBaud;
  }

  /** Bytes queued on the host side, not yet on the wire. */
  get pending(): number {
    return this.queue.length - this.head;
  }

  /** The baud rate the firmware has set (from UBRR0 and U2X0), or 0 before it enables the USART. */
  get firmwareBaud(): number {
    const u = this.usart;
    if (!u || !this.cpu || !(u.txEnable || u.rxEnable)) return 0;
    const d = this.cpu.data;
    const ubrr = ((d[megaUsart0.UBRRH]! & 0x0f) << 8) | d[megaUsart0.UBRRL]!;
    const multiplier = d[megaUsart0.UCSRA]! & UCSRA_U2X ? 8 : 16;
    return this.freqHz / (multiplier * (ubrr + 1));
  }

  /** Cycles one character takes at the firmware's settings (start, data, parity, stop bits). */
  private firmwareCyclesPerChar(): number {
    const u = this.usart!;
    const symbols = 1 + u.bitsPerChar + u.stopBits + (u.parityEnabled ? 1 : 0);
    return Math.round((symbols * this.freqHz) / this.firmwareBaud);
  }

  /** The host writes bytes (a string is sent as its character codes, which must be < 256). */
  write(data: Uint8Array | readonly number[] | string): void {
    if (typeof data === 'string') {
      for (let i = 0; i < data.length; i++) {
        const c = data.charCodeAt(i);
        if (c > 0xff) throw new RangeError(`character '${data[i]}' at ${i} is not a byte (codes 0..255)`);
        this.queue.push(c);
      }
    } else {
      for (const b of data) this.queue.push(b & 0xff);
    }
    this.s.queued += data.length;
    this.pump();
  }

  /** Drops whatever the host has not yet sent (a host closing the port). */
  flushHost(): void {
    this.queue = [];
    this.head = 0;
  }

  onByte(listener: ByteListener): () => void {
    this.byteListeners.push(listener);
    return () => (this.byteListeners = this.byteListeners.filter((l) => l !== listener));
  }

  /** Lines from the firmware, without the line end (LF; a CR before it is dropped). */
  onLine(listener: LineListener): () => void {
    this.lineListeners.push(listener);
    return () => (this.lineListeners = this.lineListeners.filter((l) => l !== listener));
  }

  /** Connects to a (new) machine's USART0; bytes in flight on the old one are lost. */
  connect(cpu: CPU, usart: AVRUSART): void {
    this.cpu = cpu;
    this.usart = usart;
    this.scheduled = false;
    this.second = null;
    usart.onByteTransmit = (b) => {
      cpu.addClockEvent(() => this.fromBoard(b), this.firmwareCyclesPerChar());
    };
    // The chip's second receive byte moves into UDR0 when the firmware reads UDR0.
    const udr = megaUsart0.UDR;
    const read = cpu.readHooks[udr]!;
    cpu.readHooks[udr] = (addr) => {
      const v = read(addr);
      if (this.second !== null) {
        const b = this.second;
        this.second = null;
        usart.writeByte(b, true);
      }
      return v;
    };
    // avr8js clears a pending receive interrupt (and RXC) on any UCSR0B write that leaves RXEN0
    // set, so a byte arriving while the firmware toggles UDRIE0 to transmit was lost. On the chip
    // those writes do not touch RXC: put it back.
    const rxc = (usart as unknown as { RXC: Parameters<CPU['queueInterrupt']>[0] }).RXC;
    const ucsrb = cpu.writeHooks[megaUsart0.UCSRB]!;
    cpu.writeHooks[megaUsart0.UCSRB] = (value, oldValue, addr, mask) => {
      const pending = cpu.data[megaUsart0.UCSRA]! & UCSRA_RXC;
      const r = ucsrb(value, oldValue, addr, mask);
      if (pending && value & UCSRB_RXEN) cpu.setInterruptFlag(rxc);
      return r;
    };
    // avr8js's UCSR0A write keeps only U2X0 and MPCM0, so it also clears the read-only flags
    // (UDRE0, RXC0). On the chip a write sets U2X0 and MPCM0 and clears TXC0 where it writes a 1;
    // the other flags keep reading what the hardware says. The stk500v2 bootloader writes UCSR0A
    // after every byte it sends (to clear TXC0) and once more as it starts the application: without
    // this UDRE0 then reads 0, and a driver that waits for it never transmits again (until UCSR0B
    // is rewritten); a byte that had just arrived would be lost too.
    const ucsra = cpu.writeHooks[megaUsart0.UCSRA]!;
    cpu.writeHooks[megaUsart0.UCSRA] = (value, oldValue, addr, mask) => {
      const r = ucsra(value, oldValue, addr, mask);
      const kept = (oldValue & UCSRA_READ_ONLY) | (oldValue & UCSRA_TXC & ~value);
      cpu.data[megaUsart0.UCSRA] = (cpu.data[megaUsart0.UCSRA]! & ~(UCSRA_READ_ONLY | UCSRA_TXC)) | kept;
      return r;
    };
    // UDRE is a level, not an event: on the chip its interrupt keeps firing while UDRE0 and
    // UDRIE0 are both set, and the flag stays set until UDR0 is written. avr8js clears the flag
    // when the interrupt is serviced, so a UDRE handler that finds its buffer empty and turns
    // UDRIE0 off (a common driver, ours among them) never transmits again. Make it level-triggered.
    (usart as unknown as { UDRE: { constant?: boolean } }).UDRE.constant = true;
    this.pump();
  }

  private fromBoard(b: number): void {
    this.s.received++;
    const t = this.now();
    for (const l of this.byteListeners) l(b, t);
    if (this.lineListeners.length === 0) return;
    if (b === 0x0a) {
      const line = this.line.endsWith('\r') ? this.line.slice(0, -1) : this.line;
      this.line = '';
      for (const l of this.lineListeners) l(line, t);
    } else if (this.line.length < 4096) {
      this.line += String.fromCharCode(b);
    }
  }

  private pump(): void {
    if (this.scheduled || !this.cpu || this.head >= this.queue.length) return;
    const now = this.now();
    const start = Math.max(now, this.wireFree);
    const arrive = start + this.hostCyclesPerByte;
    this.wireFree = arrive;
    this.scheduled = true;
    const cpu = this.cpu;
    cpu.addClockEvent(
      () => {
        if (this.cpu !== cpu) return; // the board was reset while this byte was on the wire
        this.scheduled = false;
        this.deliver(this.queue[this.head++]!);
        if (this.head > 4096 && this.head * 2 > this.queue.length) {
          this.queue = this.queue.slice(this.head);
          this.head = 0;
        }
        this.pump();
      },
      Math.max(1, Math.round(arrive - now)),
    );
  }

  private deliver(b: number): void {
    const usart = this.usart!;
    const cpu = this.cpu!;
    if (!usart.rxEnable) {
      this.s.droppedReceiverOff++;
      return;
    }
    if (cpu.data[megaUsart0.UCSRA]! & UCSRA_RXC) {
      if (this.second === null) {
        this.second = b;
        this.s.delivered++;
      } else this.s.overruns++;
      return;
    }
    usart.writeByte(b, true);
    this.s.delivered++;
  }
}
