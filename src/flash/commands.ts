/**
 * The STK500v2 commands a host needs to flash a Mega 2560 through its bootloader: the set
 * avrdude's `wiring` programmer sends (AVR068 names, values as avrdude sends them for the
 * ATmega2560, so a real STK500v2 programmer would accept them too; the bootloader ignores the
 * ISP timing bytes). Each builder returns a message body (frame.ts adds the framing); each answer
 * repeats the command byte, then a status byte (0x00 OK). docs/flashing.md lists them all.
 */

export const CMD = {
  SIGN_ON: 0x01,
  SET_PARAMETER: 0x02,
  GET_PARAMETER: 0x03,
  LOAD_ADDRESS: 0x06,
  ENTER_PROGMODE_ISP: 0x10,
  LEAVE_PROGMODE_ISP: 0x11,
  CHIP_ERASE_ISP: 0x12,
  PROGRAM_FLASH_ISP: 0x13,
  READ_FLASH_ISP: 0x14,
  READ_SIGNATURE_ISP: 0x1b,
} as const;

export const STATUS = {
  OK: 0x00,
  FAILED: 0xc0,
  CHECKSUM_ERROR: 0xc1,
  UNKNOWN: 0xc9,
} as const;

export const PARAM = {
  HW_VER: 0x90,
  SW_MAJOR: 0x91,
  SW_MINOR: 0x92,
} as const;

/** Bit 31 of a load-address word address: "the part has over 64 k words; send Load Extended Address". */
export const LOAD_EXTENDED = 0x80000000;

export const signOn = (): Uint8Array => Uint8Array.of(CMD.SIGN_ON);

export const getParameter = (id: number): Uint8Array => Uint8Array.of(CMD.GET_PARAMETER, id);

/**
 * Enter programming mode with the ATmega2560's ISP settings from avrdude's part table: timeout
 * 200 ms, stabilisation delay 100 ms, command delay 25 ms, 32 sync loops, no byte delay, poll value
 * 0x53 at index 3, and the "programming enable" instruction AC 53 00 00.
 */
export const enterProgmode = (): Uint8Array =>
  Uint8Array.of(CMD.ENTER_PROGMODE_ISP, 200, 100, 25, 32, 0, 0x53, 3, 0xac, 0x53, 0x00, 0x00);

/** Leave programming mode (pre- and post-delay 1 ms); the bootloader then starts the application. */
export const leaveProgmode = (): Uint8Array => Uint8Array.of(CMD.LEAVE_PROGMODE_ISP, 1, 1);

/**
 * Chip erase (delay 10 ms, poll method 0, instruction AC 80 00 00). The Mega's bootloader does not
 * erase (it answers FAILED on purpose and erases each page as it writes it) but it does reset its
 * erase pointer to page 0: flash.ts sends it before writing the image again from the start.
 */
export const chipErase = (): Uint8Array => Uint8Array.of(CMD.CHIP_ERASE_ISP, 10, 0, 0xac, 0x80, 0x00, 0x00);

/** Read signature byte `index` (0..2), instruction 30 00 <index> 00, answer byte at index 4. */
export const readSignature = (index: number): Uint8Array =>
  Uint8Array.of(CMD.READ_SIGNATURE_ISP, 4, 0x30, 0x00, index, 0x00);

/**
 * Load address: a *word* address, big-endian, with bit 31 set on a part with more than 64 k words
 * of flash (avrdude sets it for the 2560, whose extended address byte is bits 16..23).
 */
export function loadAddress(wordAddress: number, extended: boolean): Uint8Array {
  if (!Number.isInteger(wordAddress) || wordAddress < 0 || wordAddress > 0x7fffffff) {
    throw new RangeError(`a word address is 0..0x7FFFFFFF, got ${wordAddress}`);
  }
  const a = (wordAddress | (extended ? LOAD_EXTENDED : 0)) >>> 0;
  return Uint8Array.of(CMD.LOAD_ADDRESS, a >>> 24, (a >>> 16) & 0xff, (a >>> 8) & 0xff, a & 0xff);
}

/**
 * Program one flash page at the loaded address: size, mode 0xC1 (paged, write the page), delay
 * 10 ms, the instructions load-page-low 0x40, write-page 0x4C, read-low 0x20, poll values 00 00,
 * then the data (low byte of each word first, as it sits in flash).
 */
export function programFlash(data: Uint8Array): Uint8Array {
  if (data.length < 2 || data.length > 256 || data.length % 2 !== 0) {
    throw new RangeError(`a flash page is an even 2..256 bytes, got ${data.length}`);
  }
  const body = new Uint8Array(10 + data.length);
  body.set([CMD.PROGRAM_FLASH_ISP, data.length >> 8, data.length & 0xff, 0xc1, 10, 0x40, 0x4c, 0x20, 0, 0]);
  body.set(data, 10);
  return body;
}

/** Read `size` bytes of flash (even, 2..256) from the loaded address, instruction 0x20. */
export function readFlash(size: number): Uint8Array {
  if (!Number.isInteger(size) || size < 2 || size > 256 || size % 2 !== 0) {
    throw new RangeError(`a flash read is an even 2..256 bytes, got ${size}`);
  }
  return Uint8Array.of(CMD.READ_FLASH_ISP, size >> 8, size & 0xff, 0x20);
}

/** The answer's length in bytes (body only) for each command, for the client's timeouts. */
export function answerSize(body: Uint8Array): number {
  switch (body[0]) {
    case CMD.SIGN_ON:
      return 11; // cmd, status, length 8, "AVRISP_2"
    case CMD.GET_PARAMETER:
      return 3;
    case CMD.READ_SIGNATURE_ISP:
      return 4;
    case CMD.READ_FLASH_ISP:
      return (((body[1] ?? 0) << 8) | (body[2] ?? 0)) + 3;
    default:
      return 2;
  }
}

/** Printable text of a sign-on answer ("AVRISP_2" from the Mega's bootloader), or null. */
export function signOnName(answer: Uint8Array): string | null {
  if (answer.length < 3 || answer[0] !== CMD.SIGN_ON || answer[1] !== STATUS.OK) return null;
  const n = Math.min(answer[2]!, answer.length - 3);
  let s = '';
  for (let i = 0; i < n; i++) {
    const c = answer[3 + i]!;
    s += c >= 0x20 && c < 0x7f ? String.fromCharCode(c) : '?';
  }
  return s;
}
