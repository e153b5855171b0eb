/**
 * Flashing the Virtual Arduino from the page exactly as a real board: the Mega's real bootloader
 * in the worker, reset by DTR, src/flash's flashImage over the worker's port, with a progress bar.
 * A new board (only its bootloader) gets Arm3R firmware and the page connects to it; a student's
 * own .hex (a blink program) runs after the warning, and Install puts Arm3R back. The bad cases:
 * cancel mid-way (then installing again works), not Intel HEX, an image that does not fit.
 *
 * The board runs in real time (slower on a busy machine), so the waits are generous; what is
 * asserted is what happened, never how long it took (the time is printed).
 */
import { expect, test, type Page } from '@playwright/test';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import { openApp } from '../fixtures/app';
import { va } from './va';

test.describe.configure({ timeout: 300_000 });

/** Clicks Install and waits for the flash to end; the final message. */
async function installArm3r(page: Page): Promise<string> {
  await page.locator('#va-install').click();
  await expect(page.locator('#va-flash-progress')).toBeVisible();
  await expect(page.locator('#va-flash-msg')).toHaveText(/Installing Arm3R firmware: (writing|checking)/, {
    timeout: 60_000,
  });
  await expect(page.locator('#va-flash-msg')).toHaveText(
    /^Installed Arm3R firmware: [\d,]+ bytes written and checked/,
    {
      timeout: 240_000,
    },
  );
  await expect(page.locator('#va-flash-progress')).toBeHidden();
  return (await page.locator('#va-flash-msg').textContent()) ?? '';
}

test('a new board with only its bootloader: Install, Cancel mid-way, Install again, then the page connects to it', async ({
  page,
}) => {
  const { problems } = await openApp(page);
  await page.locator('#va-erase').click();
  // Cancel while writing: the message says where it stopped and that installing again works.
  await page.locator('#va-install').click();
  await expect(page.locator('#va-flash-msg')).toHaveText(/Installing Arm3R firmware: writing [1-9]/, {
    timeout: 120_000,
  });
  await page.locator('#va-flash-cancel').click();
  await expect(page.locator('#va-flash-msg')).toHaveText(
    /^Cancelled while writing page \d+ of \d+: the program on the board is incomplete\. Its bootloader is intact .* installing again works\.$/,
    { timeout: 60_000 },
  );
  await expect(page.locator('#va-flash-progress')).toBeHidden();
  await expect(page.locator('#va-install')).toBeEnabled();
  const t0 = Date.now();
  const msg = await installArm3r(page);
  // A figure, not an assertion: the report's time is the board's; the wall's depends on the load.
  console.log(`Virtual Arduino install: ${msg} (wall clock ${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  expect(msg).toMatch(/^Installed Arm3R firmware: \d{2},\d{3} bytes written and checked in [\d.]+ s/);
  // The page connects to what it installed, and the firmware's banner says what it is.
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)', { timeout: 60_000 });
  await expect(page.locator('#link-state')).toHaveText('idle');
  expect(problems()).toEqual([]);
});

test('a student’s own .hex: the warning, it runs (the LED blinks), Install puts Arm3R back, and the calibration in the EEPROM survives both', async ({
  page,
}) => {
  const { problems } = await openApp(page);
  // A calibration saved in the board's EEPROM first: joint 1 is really 2° more than commanded.
  await page.locator('#link-select').selectOption('virtual-arduino');
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
  await page.locator('#panel-calibration > summary').click();
  await page.locator('#cal-read').click();
  await expect(page.locator('#cal-off-1')).toHaveText(/^offset -?\d+,/);
  const now = Number.parseFloat((await page.locator('#cal-now-1').textContent()) ?? '');
  await page.locator('#cal-ref-1').fill(String(now + 2));
  await page.locator('#cal-set-1').click();
  await expect(page.locator('#cal-msg')).toContainText('Joint 1: offset');
  await page.locator('#cal-save').click();
  await expect(page.locator('#cal-msg')).toHaveText(/^Saved in the board’s EEPROM/);
  const saved = (await page.locator('#cal-off-1').textContent()) ?? '';
  expect(saved).toMatch(/^offset -?\d+,/);
  await page.locator('#va-hex-file').setInputFiles({
    name: 'blink.hex',
    mimeType: 'text/plain',
    buffer: Buffer.from(buildFixture('blink')),
  });
  await expect(page.locator('#va-hex-ask')).toBeVisible();
  await expect(page.locator('#va-hex-warning')).toContainText('replaces Arm3R’s firmware');
  await page.locator('#va-hex-confirm').click();
  await expect(page.locator('#va-flash-msg')).toHaveText(
    /^Installed blink\.hex: [\d,]+ bytes written and checked .* It is running now/,
    {
      timeout: 240_000,
    },
  );
  // Blink: the L LED goes on and off (the telemetry is 10 Hz, the blink 2 Hz).
  for (const state of ['on', 'off', 'on']) {
    await expect(page.locator('#va-led')).toHaveText(`LED L (pin 13): ${state}`, { timeout: 30_000 });
  }
  await installArm3r(page);
  await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)', { timeout: 60_000 });
  await expect(page.locator('#link-state')).toHaveText('idle', { timeout: 60_000 });
  // Two programs written over it, and the calibration is what was saved (read back with $C).
  await page.locator('#cal-read').click();
  await expect(page.locator('#cal-msg')).toHaveText('Read the calibration from the board.');
  await expect(page.locator('#cal-off-1')).toHaveText(saved);
  expect(problems()).toEqual([]);
});

test('a student’s own .hex that prints: the panel shows what it prints on its serial port, until the page connects', async ({
  page,
}) => {
  const { problems } = await openApp(page);
  await page.locator('#va-hex-file').setInputFiles({
    name: 'echo.hex',
    mimeType: 'text/plain',
    buffer: Buffer.from(buildFixture('uart_echo')),
  });
  await page.locator('#va-hex-confirm').click();
  await expect(page.locator('#va-flash-msg')).toHaveText(/^Installed echo\.hex: /, { timeout: 240_000 });
  // uart_echo prints "ready" when it starts: shown as text, not in a connection's error.
  await expect(page.locator('#va-output-view')).toBeVisible();
  await expect(page.locator('#va-output-note')).toContainText('What echo.hex prints on its serial port');
  await expect(page.locator('#va-output')).toHaveText('ready', { timeout: 60_000 });
  // The page's link takes the port: the view says it stopped, and keeps what was printed.
  await page.locator('#va-connect').click();
  await expect(page.locator('#va-output-note')).toContainText('until the port was used for something else', {
    timeout: 60_000,
  });
  await expect(page.locator('#va-output')).toHaveText('ready');
  expect(problems()).toEqual([]);
});

test('a file that is not Intel HEX, and one dropped that does not fit, are refused before the board is touched', async ({
  page,
}) => {
  await openApp(page);
  await page.locator('#va-hex-file').setInputFiles({
    name: 'notes.hex',
    mimeType: 'text/plain',
    buffer: Buffer.from('hello\n'),
  });
  await page.locator('#va-hex-confirm').click();
  await expect(page.locator('#va-flash-msg')).toHaveText(
    /^This is not an image Arm3R can install: Intel HEX line 1: a record starts with ':', got 'hello'/,
    { timeout: 60_000 },
  );
  // A sketch exported "with bootloader": data in the boot section, 0x3E000 (an extended linear
  // address record 0x0003, then 16 bytes at 0xE000), dropped on the section.
  const withBootloader = ':020000040003F7\n:10E000000C9400F00C9400F00C9400F00C9400F0D0\n:00000001FF\n';
  await page.evaluate((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'sketch.with_bootloader.hex', { type: 'text/plain' }));
    const target = document.getElementById('va-flash')!;
    for (const type of ['dragover', 'drop']) {
      target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }
  }, withBootloader);
  await expect(page.locator('#va-hex-warning')).toContainText('replaces Arm3R’s firmware');
  await expect(page.locator('#va-hex-confirm')).toHaveText('Install sketch.with_bootloader.hex');
  await page.locator('#va-hex-confirm').click();
  await expect(page.locator('#va-flash-msg')).toHaveText(
    /^This is not an image Arm3R can install: Intel HEX line 2: data at 0x3E000\.\.0x3E00F runs past the ATmega2560's application section \(253,952 bytes\).* pick the \.hex without it\.$/,
    { timeout: 60_000 },
  );
  // Nothing was written (the board may not even be powered up yet), and Install is offered.
  expect((await va(page, 'telemetry'))?.board.pagesWritten ?? 0).toBe(0);
  await expect(page.locator('#va-install')).toBeEnabled();
});
