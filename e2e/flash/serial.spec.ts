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
 * the message says the bootloader is intact, and replugged, Install again works. The wrong chip
 * cannot be mocked (the simulated chip is an ATmega2560): it is tested against the real
 * bootloader in Node (src/flash/faults.test.ts), by the same flashImage.
 */
import { expect, test } from '@playwright/test';
import { openApp } from '../fixtures/app';
import { installMockSerial, mockDo, mockLog } from '../serial/mock-serial';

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
  /^Installed Arm3R firmware: 25,\d{3} bytes written and checked in [\d.]+ s( \(\d+ messages? resent\))?\. Connected: the board says Arm3R 0\.1\.0 \(protocol 1\)\.$/;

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
    /^The port closed \(.*\) while writing page \d+ of 99: the program on the board is incomplete\. Its bootloader is intact .* installing again works/,
    { timeout: 60_000 },
  );
  await expect(page.locator('#serial-install')).toBeEnabled();
  await mockDo(page, 'replug');
  await page.locator('#serial-install').click();
  await expect(page.locator('#serial-flash-msg')).toHaveText(INSTALLED, { timeout: 400_000 });
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
});
