/**
 * Install and Update over Web Serial (web/flash/serial-flash.ts), through the mocked
 * navigator.serial (e2e/serial/mock-serial.ts), whose boards are simulated Megas with the real
 * firmware. Here they have no bootloader (programmed over ISP: `bootloader: false`), so what is
 * tested is the page's path on Web Serial up to the bootloader: the handshake offers Install or
 * Update, the page's link lets go of the port, the port is opened at 115200, the board is reset
 * through setSignals (DTR and RTS off, then on), STK500v2 sign-on goes out, and a board whose
 * bootloader does not answer gets its message, after which the page gives the board back to the
 * link.
 * With the real bootloader (`program: 'none'`, a board with only its bootloader): Install writes
 * and checks Arm3R's firmware over Web Serial and the page connects to it; unplugged mid-flash,
 * the message says the bootloader is intact, and replugged, Install again works. Another chip
 * (the real bootloader, the signature in its answers scripted by the mock: `signature`) is
 * refused in the page's words before anything is written, and the board is left as it was.
 */
import { expect, test } from '@playwright/test';
import * as stk from '../../src/flash/commands';
import { FrameDecoder } from '../../src/flash/frame';
import { openApp } from '../fixtures/app';
import { installMockSerial, mockDo, mockLog, type MockLog } from '../serial/mock-serial';

/** STK500v2 sign-on, as the flasher's first message after a reset (docs/flashing-vectors.txt). */
const SIGN_ON = '\x1b\x01\x00\x01\x0e\x01\x14';
const NO_BOOTLOADER = /^No bootloader answered on this port after 2 resets\. Is it an Arduino Mega 2560/;

test('an empty board without a bootloader: the handshake offers Install; Install resets it through setSignals and says no bootloader answered', async ({
  page,
}) => {
  // Erased, and no bootloader either: nothing on it answers.
  await installMockSerial(page, { granted: true, board: { program: 'none', bootloader: false } });
  const { problems } = await openApp(page);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#serial-fw-msg')).toHaveAttribute('data-handshake', 'none', { timeout: 30_000 });
  await expect(page.locator('#serial-fw-msg')).toContainText(
    'Install Arm3R firmware puts the firmware on it',
  );
  await expect(page.locator('#serial-install')).toHaveText('Install Arm3R firmware');
  const before = await mockLog(page);
  await page.locator('#serial-install').click();
  await expect(page.locator('#serial-flash-msg')).toHaveText(NO_BOOTLOADER, { timeout: 60_000 });
  const log = await mockLog(page);
  // The port was opened again for the flasher, at 115200, and the board reset twice by a pulse.
  expect(log.opens.length).toBe(before.opens.length + 1);
  expect(log.opens.at(-1)!.baudRate).toBe(115200);
  expect(log.signals.slice(before.signals.length).map((s) => [s.dtr, s.rts])).toEqual([
    [false, false],
    [true, true],
    [false, false],
    [true, true],
  ]);
  expect(log.written.slice(before.written.length)).toContain(SIGN_ON);
  // Nothing is left running: the section can be used again.
  await expect(page.locator('#serial-flash-progress')).toBeHidden();
  await expect(page.locator('#serial-install')).toBeEnabled();
  expect(problems().filter((p) => !/did not announce itself/.test(p))).toEqual([]);
});

test('older firmware: the handshake offers Update; when the flash cannot start the page reconnects to the board as it was', async ({
  page,
}) => {
  // The real firmware (its banner saying 0.0.9, scripted), and no bootloader.
  await installMockSerial(page, {
    granted: true,
    board: { claims: { version: '0.0.9' }, bootloader: false },
  });
  await openApp(page);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 30_000 });
  await expect(page.locator('#serial-fw-msg')).toHaveAttribute('data-handshake', 'older');
  await expect(page.locator('#serial-install')).toHaveText('Update Arm3R firmware');
  const opens = (await mockLog(page)).opens.length;
  await page.locator('#serial-install').click();
  await expect(page.locator('#serial-flash-msg')).toHaveText(NO_BOOTLOADER, { timeout: 60_000 });
  // Nothing was written, so the link is opened on the board again: its banner, still 0.0.9.
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 30_000 });
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.0.9 (protocol 1)');
  expect((await mockLog(page)).opens.length).toBe(opens + 2);
});

// A message resent is a recovery, not a failure: on a busy machine the simulated board's answers
// can come late (the count is in the message).
const INSTALLED =
  /^Installed Arm3R firmware: \d{2},\d{3} bytes written and checked in [\d.]+ s( \(\d+ messages? resent\))?\. Connected: the board says Arm3R 0\.1\.0 \(protocol 1\)\.$/;

test('a board with only its real bootloader: Install over Web Serial writes and checks Arm3R, then the page connects to it', async ({
  page,
}) => {
  test.slow();
  await installMockSerial(page, { granted: true, board: { program: 'none' } });
  const { problems } = await openApp(page);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#serial-fw-msg')).toHaveAttribute('data-handshake', 'none', { timeout: 60_000 });
  const before = await mockLog(page);
  await page.locator('#serial-install').click();
  await expect(page.locator('#serial-flash-msg')).toHaveText(
    /^Installing Arm3R firmware: (writing|checking)/,
    {
      timeout: 120_000,
    },
  );
  await expect(page.locator('#serial-flash-msg')).toHaveText(INSTALLED, { timeout: 400_000 });
  console.log(`Web Serial install: ${await page.locator('#serial-flash-msg').textContent()}`);
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)');
  await expect(page.locator('#serial-fw-msg')).toBeHidden();
  // The board was reset into its bootloader through setSignals (a DTR pulse), as the IDE does.
  const pulses = (await mockLog(page)).signals.slice(before.signals.length).map((s) => s.dtr);
  expect(pulses.slice(0, 2)).toEqual([false, true]);
  expect(problems().filter((p) => !/did not announce itself/.test(p))).toEqual([]);
});

test('unplugged mid-flash: the message says the bootloader is intact; plugged back in, Install again works', async ({
  page,
}) => {
  test.slow();
  await installMockSerial(page, { granted: true, board: { program: 'none' } });
  await openApp(page);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#serial-fw-msg')).toHaveAttribute('data-handshake', 'none', { timeout: 60_000 });
  await page.locator('#serial-install').click();
  await expect(page.locator('#serial-flash-msg')).toHaveText(/^Installing Arm3R firmware: writing [1-9]/, {
    timeout: 120_000,
  });
  await mockDo(page, 'unplug');
  await expect(page.locator('#serial-flash-msg')).toHaveText(
    /^The port closed \(.*\) while writing page \d+ of \d+: the program on the board is incomplete\. Its bootloader is intact .* installing again works/,
    { timeout: 60_000 },
  );
  await expect(page.locator('#serial-install')).toBeEnabled();
  await mockDo(page, 'replug');
  await page.locator('#serial-install').click();
  await expect(page.locator('#serial-flash-msg')).toHaveText(INSTALLED, { timeout: 400_000 });
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
});

/**
 * What the flasher sends to identify a board, as hex: sign-on, its version, programming mode, the
 * three signature bytes.
 */
const IDENTIFY = [
  stk.signOn(),
  stk.getParameter(stk.PARAM.SW_MAJOR),
  stk.getParameter(stk.PARAM.SW_MINOR),
  stk.enterProgmode(),
  stk.readSignature(0),
  stk.readSignature(1),
  stk.readSignature(2),
].map(hex);

function hex(body: Uint8Array): string {
  return Array.from(body, (b) => b.toString(16).padStart(2, '0')).join(' ');
}

/**
 * The STK500v2 messages the page sent since `from` bytes of the log (their bodies, as hex), a
 * message sent again at once counted once: sign-on is repeated until the bootloader listens, and
 * on a busy machine an answer can come late and its command be resent.
 */
function messagesSent(log: MockLog, from: number): string[] {
  const bytes = Uint8Array.from(log.written.slice(from), (c) => c.charCodeAt(0));
  const bodies = new FrameDecoder()
    .push(bytes)
    .flatMap((e) => (e.kind === 'frame' ? [hex(e.frame.body)] : []));
  return bodies.filter((b, i) => b !== bodies[i - 1]);
}

/**
 * Boards whose bootloader says another chip: an empty one (the page's link finds no banner) and,
 * to see the link given back, one with Arm3R's firmware (the page's link is open on it).
 */
const WRONG_CHIPS = [
  {
    board: 'an empty ATmega328P',
    signature: [0x1e, 0x95, 0x0f],
    program: 'none',
    says: 'This board is an ATmega328P (an Uno or a Nano?): Arm3R needs a Mega 2560 (ATmega2560). Nothing was written.',
  },
  {
    // An ATtiny85's signature: a real chip, but none the page knows by name.
    board: 'a chip the page does not know, running Arm3R',
    signature: [0x1e, 0x93, 0x0b],
    says: 'This board is an unknown chip (signature 1E 93 0B): Arm3R needs a Mega 2560 (ATmega2560). Nothing was written.',
  },
] as const;

for (const chip of WRONG_CHIPS) {
  test(`a bootloader on ${chip.board}: Install refuses it in plain words, writes nothing, and leaves the board and the section as they were`, async ({
    page,
  }) => {
    test.slow();
    // The real bootloader, its signature answers scripted as another chip's.
    const empty = 'program' in chip;
    await installMockSerial(page, {
      granted: true,
      board: { signature: chip.signature, ...(empty ? { program: 'none' } : {}) },
    });
    const { problems } = await openApp(page);
    await page.locator('#serial-connect').click();
    const fwMsg = page.locator('#serial-fw-msg');
    if (empty) await expect(fwMsg).toHaveAttribute('data-handshake', 'none', { timeout: 60_000 });
    else await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)', { timeout: 60_000 });
    const linkState = page.locator('#link-state');
    await expect(linkState).toHaveText(empty ? 'disconnected' : 'idle');
    const shown = { handshake: await fwMsg.getAttribute('data-handshake'), fw: await fwMsg.textContent() };
    const before = await mockLog(page);

    for (let attempt = 1; attempt <= 2; attempt++) {
      await page.locator('#serial-install').click();
      // The flasher got as far as the signature (all three bytes) and no further: no address
      // loaded, no page written, not even a chip erase.
      await expect
        .poll(async () => messagesSent(await mockLog(page), before.written.length), { timeout: 60_000 })
        .toEqual(Array.from({ length: attempt }, () => IDENTIFY).flat());
      await expect(page.locator('#serial-flash-msg')).toHaveText(chip.says, { timeout: 60_000 });
      // The section can be used again (the loop's second Install is refused the same way).
      await expect(page.locator('#serial-flash-progress')).toBeHidden();
      await expect(page.locator('#serial-install')).toBeEnabled();
      await expect(page.locator('#serial-hex-file')).toBeEnabled();
      // The board is given back as it was: a link that was open is open again on its firmware.
      await expect(linkState).toHaveText(empty ? 'disconnected' : 'idle');
      if (!empty) await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)');
      await expect(fwMsg).toHaveAttribute('data-handshake', shown.handshake!);
      await expect(fwMsg).toHaveText(shown.fw!);
    }
    // Nothing went to the bootloader after the refusals either.
    expect(messagesSent(await mockLog(page), before.written.length)).toEqual([...IDENTIFY, ...IDENTIFY]);
    // Each Install opened the port for the flasher; on the connected board the link opened it again.
    expect((await mockLog(page)).opens.length - before.opens.length).toBe(empty ? 2 : 4);
    expect(problems().filter((p) => !/did not announce itself/.test(p))).toEqual([]);
  });
}
