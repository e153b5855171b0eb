/**
 * The I2C bus behind avr8js's TWI (master only): devices by 7-bit address, and the bus time.
 *
 * avr8js completes every TWI step at once; a real transfer takes the bus time, and that is what
 * decides whether an LCD update stalls the firmware's main loop. So each step completes after
 * the time it takes on the wire at the SCL rate the firmware set (TWBR, TWPS): a start or stop
 * condition one SCL period, an address or data byte nine (8 bits and the acknowledge).
 */
import type { AVRTWI, CPU, TWIEventHandler } from 'avr8js';

/** A device on the bus. Return true from `write` to acknowledge the byte. */
export interface I2cDevice {
  /** A start (or repeated start) addressed this device, for writing or reading. */
  begin?(write: boolean): void;
  write(byte: number): boolean;
  /** The byte the device puts on the bus when the master reads. */
  read?(): number;
  /** Stop condition (or a start addressed to another device). */
  end?(): void;
}

export interface I2cStats {
  readonly transactions: number;
  readonly bytesWritten: number;
  readonly nacks: number;
}

export class I2cBus implements TWIEventHandler {
  private readonly devices = new Map<number, I2cDevice>();
  private current: I2cDevice | null = null;
  private twi: AVRTWI | null = null;
  private cpu: CPU | null = null;
  private stats = { transactions: 0, bytesWritten: 0, nacks: 0 };

  constructor(private readonly freqHz: number) {}

  /** Puts `device` at 7-bit address `address` (0x08..0x77). */
  attach(address: number, device: I2cDevice): void {
    if (!Number.isInteger(address) || address < 0x08 || address > 0x77) {
      throw new RangeError(`I2C address 0x${address.toString(16)} is outside the 7-bit range 0x08..0x77`);
    }
    this.devices.set(address, device);
  }

  get statistics(): I2cStats {
    return { ...this.stats };
  }

  /** Connects the bus to a (new) machine's TWI; devices keep their state, as on a board reset. */
  connect(cpu: CPU, twi: AVRTWI): void {
    this.cpu = cpu;
    this.twi = twi;
    this.current = null;
    twi.eventHandler = this;
  }

  /** CPU cycles one SCL period takes at the rate the firmware has set. */
  private bitCycles(): number {
    const twi = this.twi!;
    return Math.max(1, Math.round(this.freqHz / twi.sclFrequency));
  }

  private later(bits: number, fn: () => void): void {
    this.cpu!.addClockEvent(fn, bits * this.bitCycles());
  }

  start(_repeated: boolean): void {
    this.current?.end?.();
    this.current = null;
    this.later(1, () => this.twi!.completeStart());
  }

  stop(): void {
    this.current?.end?.();
    this.current = null;
    this.later(1, () => this.twi!.completeStop());
  }

  connectToSlave(addr: number, write: boolean): void {
    const device = this.devices.get(addr) ?? null;
    this.current = device;
    if (device) {
      this.stats.transactions++;
      device.begin?.(write);
    } else {
      this.stats.nacks++;
    }
    this.later(9, () => this.twi!.completeConnect(device !== null));
  }

  writeByte(value: number): void {
    const ack = this.current ? this.current.write(value) : false;
    if (ack) this.stats.bytesWritten++;
    else this.stats.nacks++;
    this.later(9, () => this.twi!.completeWrite(ack));
  }

  readByte(_ack: boolean): void {
    const value = this.current?.read?.() ?? 0xff;
    this.later(9, () => this.twi!.completeRead(value));
  }
}
