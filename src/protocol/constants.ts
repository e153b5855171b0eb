/**
 * Protocol constants (docs/protocol.md), the same numbers as firmware/arm3r/config.h and error.h.
 */

/** The protocol version this codec speaks; the banner's `proto:` must equal it. */
export const PROTOCOL_VERSION = 1;
export const FIRMWARE_NAME = 'Arm3R';

/** Bytes of the firmware's receive buffer: unanswered line bytes the host may have outstanding. */
export const RX_BUFFER_BYTES = 128;
/** Longest line the firmware accepts, without its line end. */
export const LINE_MAX = 80;
/** Setpoint queue slots (the default when the banner has no `queue=`). */
export const QUEUE_SLOTS = 32;
/** What `$L` takes for a joint's min and max, 0.01 degree (docs/protocol.md 5.4). */
export const JOINT_LIMIT_RANGE: readonly [number, number] = [-18000, 18000];
/**
 * How far outside its limits a joint's commanded angle may start, 0.01 degree (config.h
 * ARM3R_START_MARGIN): the soft start (boot, `$E 1`) begins at a measured angle within the limits
 * +- this and ramps in, so only then is a command outside the limits, and never by more.
 */
export const START_MARGIN = 1000;
/**
 * The most data lines (`[TAG:...]`, messages not counted) the firmware writes before one reply
 * (`$C` writes 10), with room to spare, and the most bytes of them: past either, what comes is
 * not the firmware speaking (docs/protocol.md 3.7).
 */
export const DATA_LINES_MAX = 32;
export const DATA_BYTES_MAX = 4096;
/** Servo frame (interpolation step), ms. */
export const FRAME_MS = 20;
/** The stream period `$P` takes and reports (docs/protocol.md 5.2), ms. */
export const PERIOD_MS: readonly [number, number] = [5, 1000];
/** Host silence during a stream that latches ALARM:1, ms. */
export const WATCHDOG_MS = 1000;
/** Largest line number. */
export const LINE_NUMBER_MAX = 999_999_999;

/**
 * Single-byte real-time commands (section 4): send them between whole lines. `cancel` is ASCII CAN
 * (0x18): drops the queue and brings the arm to rest without latching (unlike `stop`).
 */
export const REALTIME = {
  status: '?',
  hold: '!',
  resume: '~',
  stop: '^',
  cancel: '\x18',
} as const;
export type RealtimeByte = (typeof REALTIME)[keyof typeof REALTIME];

/** Error codes (section 3.3). 1..9 are transmission errors (resend), 20+ command errors (final). */
export const ERROR = {
  checksum: 1,
  noChecksum: 2,
  sequence: 3,
  tooLong: 4,
  overflow: 5,
  badChar: 6,
  numberRequired: 7,
  unknown: 20,
  number: 21,
  fields: 22,
  range: 23,
  limit: 24,
  stopped: 25,
  alarm: 26,
  busy: 27,
  servosOff: 28,
  eeprom: 29,
  cancelled: 30,
} as const;

/** Transmission errors (1..9) mean "resend from N"; command errors (20 and up) are final. */
export const isResendCode = (code: number): boolean => code >= 1 && code <= 9;

/** Alarm codes (section 3.5). */
export const ALARM = { hostSilent: 1 } as const;

/**
 * The ranges `$C j offset dir uspd center` takes for a joint (firmware/arm3r/settings.cpp,
 * validate_joint_cal): offset 0.01 deg, uspd 0.01 us per degree, center us.
 */
export const JOINT_CAL_RANGE = {
  offset: [-18000, 18000],
  uspd: [500, 2000],
  center: [1000, 2000],
} as const satisfies Record<string, readonly [number, number]>;
