/**
 * The rules of real boards (issue 11, section 4) and the version handshake (section 2), in the
 * page against the mocked navigator.serial (mock-serial.ts) with the real firmware behind it: the
 * chooser's filters, several allowed ports (the user picks), two identical boards, a port left
 * open by a failed teardown, Reset board (nothing written until the firmware's banner, so the
 * real bootloader starts it), and the board's firmware version against the page's, an empty board
 * (only its bootloader) included. What the real firmware cannot be (another version in its
 * banner, another sketch) the mock scripts, and the tests say so. Every check is on what was
 * written or shown, none on how long it took.
 */
import { expect as baseExpect, test, type Page } from '@playwright/test';
import { openApp } from '../fixtures/app';
import { installMockSerial, mockDo, mockLog, writtenLines, type MockSerialOptions } from './mock-serial';

// The board is the real firmware simulated in a worker on this machine: on a busy one it runs
// slower than real time, and the page with it. Waits are for content (what was shown, written or
// answered), never for how soon; they are given time enough for a starved board.
const expect = baseExpect.configure({ timeout: 30_000 });
test.describe.configure({ timeout: 180_000 });

const MEGA = { usbVendorId: 0x2341, usbProductId: 0x0042 };
const CH340 = { usbVendorId: 0x1a86, usbProductId: 0x7523 };

async function open(page: Page, options: MockSerialOptions = {}) {
  await installMockSerial(page, options);
  return openApp(page);
}

async function connected(page: Page, options: MockSerialOptions = {}) {
  await open(page, options);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
}

test('the chooser offers Arduinos and the clones’ USB-serial chips; Show all drops the filter', async ({
  page,
}) => {
  await open(page);
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
  await page.locator('#serial-connect').click(); // disconnect
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  await page.locator('#serial-show-all').check();
  await page.locator('#serial-choose').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
  expect((await mockLog(page)).filters).toEqual([[0x2341, 0x2a03, 0x1a86, 0x0403, 0x10c4], null]);
});

test('several allowed ports: listed, none opened until the user picks one', async ({ page }) => {
  await open(page, {
    boards: [
      { info: MEGA, granted: true },
      { info: CH340, granted: true },
    ],
  });
  const list = page.locator('#serial-ports');
  await expect(list.locator('option')).toHaveText([
    'Choose a board…',
    'Arduino Mega 2560 (2341:0042)',
    'CH340 USB-serial (1a86:7523)',
  ]);
  await expect(page.locator('#serial-port')).toContainText('may use 2 serial ports: choose the board');
  await expect(page.locator('#serial-connect')).toBeDisabled();
  await list.selectOption({ label: 'CH340 USB-serial (1a86:7523)' });
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
  const log = await mockLog(page);
  expect(log.opens.map((o) => o.board)).toEqual([1]);
  expect(log.requestPortCalls).toBe(0);
  await expect(list).toHaveValue('1'); // the list shows the one in use
  await expect(list).toBeDisabled();
});

test('two identical boards: numbered, Identify resets the one picked; a replug is not taken for either', async ({
  page,
}) => {
  await open(page, {
    boards: [
      { info: MEGA, granted: true },
      { info: MEGA, granted: true },
    ],
  });
  const list = page.locator('#serial-ports');
  await expect(list.locator('option')).toHaveText([
    'Choose a board…',
    'Arduino Mega 2560, 1 of 2 alike (2341:0042)',
    'Arduino Mega 2560, 2 of 2 alike (2341:0042)',
  ]);
  await list.selectOption({ index: 2 });
  await page.locator('#serial-identify').click();
  await expect.poll(async () => (await mockLog(page)).signals.length).toBe(2);
  let log = await mockLog(page);
  expect(log.signals.map((s) => [s.board, s.dtr])).toEqual([
    [1, false],
    [1, true],
  ]);
  // Identify closes the port 50 ms after the pulse (pulseReset's wait): poll for it too.
  await expect.poll(async () => (await mockLog(page)).closes).toBe(1);
  // Connected to the second, unplugged, plugged back: it could be either, so the page asks.
  await page.locator('#serial-connect').click();
  await expect(page.locator('#link-state')).toHaveText('idle');
  await mockDo(page, 'unplug');
  await expect(page.locator('#link-state')).toHaveText('disconnected');
  await mockDo(page, 'replug');
  await expect(page.locator('#serial-port')).toContainText(
    '2 boards look alike: choose it in the Board list',
  );
  log = await mockLog(page);
  expect(log.opens.map((o) => o.board)).toEqual([1, 1]); // Identify's open and the Connect: no reconnect
  await expect(page.locator('#link-state')).toHaveText('disconnected');
});

test('a port left open by a failed teardown: Connect closes it and opens it again', async ({ page }) => {
  await connected(page, { granted: true, leftOpen: true });
  const log = await mockLog(page);
  expect(log.invalidState).toBe(1);
  expect(log.closes).toBe(1);
  expect(log.opens).toHaveLength(1);
  await expect(page.locator('#serial-msg')).not.toContainText('disconnect first');
});

test('Reset board: a DTR pulse, nothing written until the firmware’s banner, then N0 $I', async ({
  page,
}) => {
  await connected(page);
  const before = (await mockLog(page)).written.length;
  await page.locator('#serial-reset').click();
  await expect(page.locator('#serial-msg')).toContainText('The board was reset and has started again');
  await expect(page.locator('#link-state')).toHaveText('idle');
  const log = await mockLog(page);
  expect(log.signals.map((s) => [s.dtr, s.rts])).toEqual([
    [false, false],
    [true, true],
  ]);
  // The bootloader started the firmware again (its second banner): the page wrote nothing from
  // the reset (DTR on) until it had read that banner (a byte in the bootloader's wait would have
  // kept it there for 5 s, and the link would have given up).
  expect(log.bannerAt).toHaveLength(2);
  const resetAt = log.signals[1]!.at;
  expect(log.writeAt.filter((t) => t > resetAt && t < log.bannerAt[1]!)).toEqual([]);
  const after = writtenLines({ ...log, written: log.written.slice(before) });
  expect(after[0]).toMatch(/^N0 \$I\*/);
  await expect(page.locator('#errors')).not.toContainText('reset');
});

test.describe('the version handshake', () => {
  test('the same version as the page ships: nothing to say', async ({ page }) => {
    await connected(page);
    await expect(page.locator('#serial-fw')).toHaveText('Arm3R 0.1.0 (protocol 1)');
    await expect(page.locator('#serial-fw-msg')).toHaveAttribute('data-handshake', 'same');
    await expect(page.locator('#serial-fw-msg')).toBeHidden();
  });

  test('an older firmware (scripted: the real one, its banner saying 0.0.9): said, with what to do', async ({
    page,
  }) => {
    await connected(page, { board: { claims: { version: '0.0.9' } } });
    const msg = page.locator('#serial-fw-msg');
    await expect(msg).toHaveAttribute('data-handshake', 'older');
    await expect(msg).toContainText('Arm3R 0.0.9 (protocol 1), older than this page’s Arm3R 0.1.0');
    await expect(msg).toContainText('Update installs this page’s firmware');
  });

  test('a newer firmware (scripted: its banner saying 0.2.0): the page says it is the older one', async ({
    page,
  }) => {
    await connected(page, { board: { claims: { version: '0.2.0' } } });
    const msg = page.locator('#serial-fw-msg');
    await expect(msg).toHaveAttribute('data-handshake', 'newer');
    await expect(msg).toContainText('this page is older than the board’s firmware');
  });

  test('a newer protocol (scripted: its banner saying protocol 2): refused, the page says it is the older one', async ({
    page,
  }) => {
    await open(page, { board: { claims: { version: '1.0.0', protocol: 2 } } });
    await page.locator('#serial-connect').click();
    const msg = page.locator('#serial-fw-msg');
    await expect(msg).toHaveAttribute('data-handshake', 'newer');
    await expect(msg).toContainText('This page cannot talk to it');
    await expect(page.locator('#link-state')).toHaveText('disconnected');
  });

  test('another sketch (scripted: no banner, a line every 500 ms): Install offered', async ({ page }) => {
    await open(page, { board: { scripted: 'another-sketch' } });
    await page.locator('#serial-connect').click();
    const msg = page.locator('#serial-fw-msg');
    await expect(msg).toHaveAttribute('data-handshake', 'none');
    await expect(msg).toContainText('it sent “Hello from my sketch”');
    await expect(msg).toContainText('Install Arm3R firmware');
    await expect(page.locator('#link-state')).toHaveText('disconnected');
  });

  test('an empty board (only its bootloader, the real one): nothing came, Install offered', async ({
    page,
  }) => {
    await open(page, { board: { program: 'none' } });
    await page.locator('#serial-connect').click();
    const msg = page.locator('#serial-fw-msg');
    await expect(msg).toHaveAttribute('data-handshake', 'none');
    await expect(msg).toContainText('nothing came from it (an empty board');
  });
});
