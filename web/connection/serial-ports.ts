/**
 * The serial ports this page may use, and which one Connect opens (field notes, section 4; issue
 * 11, section 4, the rules of real boards):
 *
 * - The browser's chooser (`requestPort`, only from a click) lists the boards Arm3R runs on first:
 *   genuine Arduinos (USB vendor 0x2341, 0x2A03) and the USB-serial chips of clones and adapters
 *   (CH340 0x1A86, FTDI 0x0403, CP210x 0x10C4). "Show all ports" drops the filter.
 * - Ports the user allowed before (`getPorts()`) are listed. With one, Connect opens it without
 *   asking. With several, none is opened until the user picks one: `getPorts()[0]` is whichever
 *   the browser lists first, not the board on the desk.
 * - Web Serial tells ports apart only by USB vendor and product id, so two identical boards
 *   (two Megas) look the same: they are numbered in the list ("1 of 2") and Identify resets the
 *   one picked, so its LED blinks (opening the port resets a Mega).
 * - A replugged board is a new SerialPort with the same ids. The page reconnects to it only when
 *   nothing else it may use has those ids; otherwise it asks (never the wrong board silently).
 */
import { describeOpenError, webSerialUnavailable } from './webserial-errors';

/** The chooser's filters: Arduino boards and the USB-serial chips clones use. */
/**
 * How long Connect waits for the browser's port chooser to be answered. A person picks a board in
 * seconds; a headless browser shows no chooser, and there `requestPort()` never settles, which
 * would leave Connect (and every script call after it) waiting for ever.
 */
export const CHOOSER_TIMEOUT_MS = 60_000;

/** Why Connect gave up on the chooser (the page shows it; window.arm3r.connect rejects with it). */
export const CHOOSER_UNANSWERED = `No serial port was chosen within ${CHOOSER_TIMEOUT_MS / 1000} s, so nothing was opened: press Connect again and choose the board in the browser’s list. A browser with no list to show (a headless test) can only open a port allowed before, or use the Virtual Arduino.`;

export const PORT_FILTERS: readonly SerialPortFilter[] = [
  { usbVendorId: 0x2341 },
  { usbVendorId: 0x2a03 },
  { usbVendorId: 0x1a86 },
  { usbVendorId: 0x0403 },
  { usbVendorId: 0x10c4 },
];

const VENDORS: Readonly<Record<number, string>> = {
  0x2341: 'Arduino',
  0x2a03: 'Arduino',
  0x1a86: 'CH340 USB-serial',
  0x0403: 'FTDI USB-serial',
  0x10c4: 'CP210x USB-serial',
};
/** Arduino product ids of the Mega 2560 (R3 and earlier). */
const MEGA_PIDS = new Set([0x0010, 0x0042]);

const hex4 = (v: number | undefined) => (v ?? 0).toString(16).padStart(4, '0');

/**
 * A short name for a port: what it is, then `which` (to tell identical boards apart), then its USB
 * vendor:product ids, so a narrow list cuts the ids first.
 */
export function portName(info: SerialPortInfo | null, which = ''): string {
  if (!info || info.usbVendorId === undefined) return `serial port${which} (not USB)`;
  const v = info.usbVendorId;
  const who =
    (v === 0x2341 || v === 0x2a03) && MEGA_PIDS.has(info.usbProductId ?? -1)
      ? 'Arduino Mega 2560'
      : (VENDORS[v] ?? 'USB serial device');
  return `${who}${which} (${hex4(v)}:${hex4(info.usbProductId)})`;
}

export const sameIds = (a: SerialPortInfo | null, b: SerialPortInfo | null): boolean =>
  !!a &&
  !!b &&
  a.usbVendorId !== undefined &&
  a.usbVendorId === b.usbVendorId &&
  a.usbProductId === b.usbProductId;

/** One port the user may pick, with a label that tells identical boards apart by their place. */
export interface PortChoice {
  readonly port: SerialPort;
  readonly label: string;
  /** Other ports in the list with the same USB ids (another identical board). */
  readonly alike: number;
}

type Listener = () => void;

export class SerialPorts {
  /** Ports the page may open (granted), in the order the browser listed or the user added them. */
  private ports: SerialPort[] = [];
  /** The port Connect opens, or null: Connect shows the chooser (none allowed) or asks to pick. */
  selected: SerialPort | null = null;
  /** Next Connect shows the chooser even when a port is selected. */
  chooseNext = false;
  /** The chooser lists every serial port, not only Arduinos and USB-serial chips. */
  showAll = false;
  /** The last port opened, by its USB ids (a replug is a new SerialPort with the same ids). */
  lastInfo: SerialPortInfo | null = null;
  /** Said when a board came back but could not be told from another (see replugged). */
  notice: string | null = null;
  private readonly listeners = new Set<Listener>();
  private readonly replugListeners = new Set<(port: SerialPort) => void>();
  private started = false;

  /** getPorts() at load, and the connect/disconnect listeners. */
  async start(): Promise<void> {
    if (this.started || webSerialUnavailable()) return;
    this.started = true;
    navigator.serial.addEventListener('connect', (ev) => this.connected(ev.target as SerialPort));
    navigator.serial.addEventListener('disconnect', (ev) => this.disconnected(ev.target as SerialPort));
    const granted = await navigator.serial.getPorts().catch(() => [] as SerialPort[]);
    for (const p of granted) if (!this.ports.includes(p)) this.ports.push(p);
    if (!this.selected && this.ports.length === 1) this.selected = this.ports[0]!;
    this.changed();
  }

  /** The ports to pick from, labelled; identical boards are numbered ("1 of 2"). */
  choices(): PortChoice[] {
    return this.ports.map((port) => {
      const info = port.getInfo();
      const twins = this.ports.filter((p) => sameIds(p.getInfo(), info));
      const label = portName(
        info,
        twins.length > 1 ? `, ${twins.indexOf(port) + 1} of ${twins.length} alike` : '',
      );
      return { port, label, alike: twins.length - 1 };
    });
  }

  /** The user picked a port in the list. */
  select(port: SerialPort | null): void {
    this.selected = port && this.ports.includes(port) ? port : null;
    this.notice = null;
    this.changed();
  }

  /**
   * The port to open: the selected one, or the user's choice in the browser's list (needs a
   * click: requestPort). Several allowed and none picked: asks the user to pick, opens nothing.
   */
  async pick(): Promise<SerialPort> {
    const why = webSerialUnavailable();
    if (why) throw new Error(why);
    if (this.selected && !this.chooseNext) return this.selected;
    if (this.ports.length > 1 && !this.chooseNext)
      throw new Error(
        `This page may use ${this.ports.length} serial ports: choose the board in the Board list first (Identify resets the one chosen, so its LED blinks).`,
      );
    this.chooseNext = false;
    let port: SerialPort;
    const asked = navigator.serial.requestPort(this.showAll ? {} : { filters: [...PORT_FILTERS] });
    let timer: ReturnType<typeof setTimeout> | undefined;
    const unanswered = new Promise<null>((resolve) => {
      timer = setTimeout(() => resolve(null), CHOOSER_TIMEOUT_MS);
    });
    try {
      const chosen = await Promise.race([asked, unanswered]);
      if (!chosen) {
        // Chosen after all, later: the port is the page's to use (the Board list shows it).
        void asked.then(
          (p) => this.granted(p),
          () => undefined,
        );
        throw new Error(CHOOSER_UNANSWERED);
      }
      port = chosen;
    } catch (e) {
      if (e instanceof Error && e.message === CHOOSER_UNANSWERED) throw e;
      throw new Error(describeOpenError(e, this.showAll), { cause: e });
    } finally {
      clearTimeout(timer);
    }
    if (!this.ports.includes(port)) this.ports.push(port);
    this.selected = port;
    this.notice = null;
    this.changed();
    return port;
  }

  /** A port the user allowed in the chooser after the page stopped waiting for it. */
  private granted(port: SerialPort): void {
    if (this.ports.includes(port)) return;
    this.ports.push(port);
    if (!this.selected && this.ports.length === 1) this.selected = port;
    this.changed();
  }

  /** Called with the port when a link opens on it. */
  used(port: SerialPort): void {
    this.lastInfo = port.getInfo();
    this.changed();
  }

  onChange(l: Listener): () => void {
    this.listeners.add(l);
    return () => this.listeners.delete(l);
  }

  /**
   * The board that was used last came back (a new SerialPort with the same USB ids), and nothing
   * else the page may use has those ids: it is that board.
   */
  onReplug(l: (port: SerialPort) => void): () => void {
    this.replugListeners.add(l);
    return () => this.replugListeners.delete(l);
  }

  private connected(port: SerialPort): void {
    if (!this.ports.includes(port)) this.ports.push(port);
    const info = port.getInfo();
    const mine = sameIds(this.lastInfo, info);
    const alike = this.ports.filter((p) => p !== port && sameIds(p.getInfo(), info));
    if (mine && alike.length === 0) {
      this.selected = port;
      this.notice = null;
      this.changed();
      for (const l of [...this.replugListeners]) l(port);
      return;
    }
    if (mine)
      this.notice = `A board like the one unplugged (${portName(info)}) is back, but ${alike.length + 1} boards look alike: choose it in the Board list and Connect (Identify makes its LED blink).`;
    if (!this.selected && this.ports.length === 1) this.selected = port;
    this.changed();
  }

  private disconnected(port: SerialPort): void {
    // An unplugged port is never opened again (a replug is a new one): drop it.
    this.ports = this.ports.filter((p) => p !== port);
    if (this.selected === port) this.selected = null;
    this.changed();
  }

  /** Whether the board last used is unplugged (it was used, and no port with its ids is here). */
  get lastUnplugged(): boolean {
    return !!this.lastInfo && !this.ports.some((p) => sameIds(p.getInfo(), this.lastInfo));
  }

  private changed(): void {
    for (const l of [...this.listeners]) l();
  }
}

export const serialPorts = new SerialPorts();
