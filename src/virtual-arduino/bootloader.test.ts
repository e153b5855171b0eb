/**
 * The Virtual Arduino with the Mega's real stk500v2 bootloader: the boot reset vector, MCUSR as
 * the bootloader reads it, self-programming (page erase and write, 4.5 ms each, the boot section
 * protected, a reset mid-write), and a bare avr-libc program transmitting after it (the avr8js
 * UCSR0A bug uart.ts works around). On simulated time.
 */
import { describe, expect, it } from 'vitest';
import { bootloaderHex } from '../../test-support/flash/flash-bench';
import { buildFixture } from '../../test-support/virtual-arduino/avr-fixtures/build';
import { encodeFrame } from '../flash/frame';
import * as cmd from '../flash/commands';
import { VirtualMega } from './virtual-mega';

const bootloader = bootloaderHex();

/** Runs until `text` has appeared in the board's output; the simulated ms it appeared at. */
function waitText(vm: VirtualMega, out: () => string, text: string, maxMs: number): number {
  expect(
    vm.runUntil(() => out().includes(text), maxMs, 800),
    `"${text}" within ${maxMs} ms`,
  ).toBe(true);
  return vm.timeS * 1000;
}

function board(app: string | null) {
  const vm = new VirtualMega(app, { bootloader, lcdAddress: null });
  let text = '';
  const bytes: number[] = [];
  vm.serial.onByte((b) => {
    bytes.push(b);
    text += String.fromCharCode(b);
  });
  return { vm, out: () => text, bytes, clear: () => ((text = ''), (bytes.length = 0)) };
}

describe('the Virtual Arduino boots the real bootloader', { timeout: 120_000 }, () => {
  it('starts at the boot reset vector, waits 0.83 s, then runs a bare avr-libc program that transmits', () => {
    const b = board(buildFixture('uart_echo'));
    expect(b.vm.cpu.pc).toBe(0x1f000);
    const at = waitText(b.vm, b.out, 'ready\n', 1500);
    // The bootloader's wait (20,000 loops of about 42 us), measured 834.8 ms.
    expect(at).toBeGreaterThan(820);
    expect(at).toBeLessThan(850);
    b.vm.serial.write('abc');
    waitText(b.vm, b.out, 'ABC', 10);
  });

  it('after a watchdog reset, slides back into itself and waits again, as on a real Mega', () => {
    // The bootloader reads WDRF and calls the program at word 0 with EICALL, but its own startup
    // code set EIND to 1 (its vectors are above 128 kB), so the call lands at word 0x10000: erased
    // flash (0xFFFF) up to the boot section, where the bootloader starts again, with MCUSR now
    // cleared, and waits its 0.83 s. This image on a board does the same.
    const b = board(buildFixture('wdt'));
    waitText(b.vm, b.out, 'boot 0\n', 1500); // the bootloader clears MCUSR before the program reads it
    b.vm.serial.write('w');
    const bite = waitText(b.vm, b.out, 'wdt\n', 10);
    b.clear();
    const again = waitText(b.vm, b.out, 'boot 0\n', 1500) - bite;
    expect(again).toBeGreaterThan(16 + 820); // the 16 ms watchdog, then the whole wait
    expect(again).toBeLessThan(16 + 860);
    expect(b.vm.resets.watchdog).toBe(1);
    b.clear();
    const t0 = b.vm.timeS * 1000;
    b.vm.reset('external');
    expect(waitText(b.vm, b.out, 'boot 0\n', 1500) - t0).toBeGreaterThan(820);
  });

  it('writes a page in the page erase and write time (4.5 ms each); a reset mid-erase loses it', () => {
    const b = board(buildFixture('uart_echo'));
    const before = b.vm.flash.slice(0, 128);
    b.vm.runMs(5);
    const page = new Uint8Array(256).fill(0x5a);
    const send = (seq: number, body: Uint8Array) => b.vm.serial.write(encodeFrame(seq, body));
    send(1, cmd.loadAddress(0, true));
    b.vm.runMs(5);
    b.clear();
    send(2, cmd.programFlash(page));
    const frameEnd = b.vm.timeS * 1000 + 266 * 0.0868 + 6 * 0.0868;
    expect(b.vm.runUntil(() => b.bytes.length >= 8, 50, 16)).toBe(true);
    const answered = b.vm.timeS * 1000;
    expect(answered - frameEnd).toBeGreaterThan(9); // erase + write, then an 8-byte answer
    expect(answered - frameEnd).toBeLessThan(9 + 8 * 0.0868 + 0.5);
    expect(Array.from(b.vm.flash.subarray(0, 4))).toEqual([0x5a5a, 0x5a5a, 0x5a5a, 0x5a5a]);
    expect(b.vm.spm).toMatchObject({ erases: 1, writes: 1, fills: 128, refused: 0 });

    // A reset 2 ms into the erase of page 1: the page is as it was.
    const page1 = () => Array.from(b.vm.flash.subarray(128, 256));
    const old1 = page1();
    send(3, cmd.programFlash(page));
    b.vm.runMs(272 * 0.0868 + 2);
    b.vm.reset('external');
    b.vm.runMs(5);
    expect(page1()).toEqual(old1);

    // A fresh bootloader erases at its own pointer, page 0, whatever address is loaded: page 1 is
    // written without an erase (old AND new, as flash programs), page 0 is erased. Hence the
    // flasher writes every page in order from page 0.
    send(1, cmd.loadAddress(128, true));
    b.vm.runMs(5);
    send(2, cmd.programFlash(page));
    b.vm.runMs(40);
    expect(page1()).toEqual(old1.map((w) => w & 0x5a5a));
    expect(Array.from(b.vm.flash.subarray(0, 128)).every((w) => w === 0xffff)).toBe(true);
    expect(before.some((w) => w !== 0xffff)).toBe(true);
  });

  it('refuses to erase or write its own boot section', () => {
    const b = board(null);
    const boot = b.vm.flash.slice(0x1f000);
    b.vm.runMs(5);
    b.vm.serial.write(encodeFrame(1, cmd.loadAddress(0x1f000, true)));
    b.vm.runMs(5);
    b.vm.serial.write(encodeFrame(2, cmd.programFlash(new Uint8Array(256))));
    b.vm.runMs(40);
    expect(b.vm.spm.refused).toBe(1);
    expect(b.vm.flash.slice(0x1f000)).toEqual(boot);
  });
});
