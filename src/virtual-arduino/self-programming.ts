/**
 * Self-programming (SPM) for avr8js on the ATmega2560, which avr8js 0.21 runs as a no-op: what a
 * bootloader needs to write the application section (datasheet 2549Q, section 29).
 *
 * A bootloader stores an operation in SPMCSR (data address 0x57) and executes `spm` within four
 * cycles, with the flash address in RAMPZ:Z and, for a buffer fill, the word in R1:R0:
 *
 *   SPMEN alone        fill the temporary page buffer's word at Z (bits 7..1: 128 words)
 *   PGERS | SPMEN      erase the page at RAMPZ:Z (4.5 ms)
 *   PGWRT | SPMEN      write the page buffer to the page at RAMPZ:Z (4.5 ms), then clear the buffer
 *   RWWSRE | SPMEN     re-enable reading the RWW section (clears RWWSB) and clear the buffer
 *
 * During an erase or a write SPMEN stays set (a bootloader polls it: boot_spm_busy_wait) and
 * RWWSB is set until RWWSRE; the page changes when the operation ends, so a reset during those
 * 4.5 ms loses it, as it would on the chip (the datasheet's worst case; its typical is 3.7 ms).
 * A page write programs bits from 1 to 0 only (the result is the page AND the buffer): writing a
 * page that was not erased gives what the chip gives, not the new data.
 *
 * How it is wired: avr8js cannot hook an instruction, so the operation runs when the store to
 * SPMCSR is directly followed by `spm` (0x95E8), which is how avr-libc's boot.h writes every one
 * of them (the stk500v2 bootloader included); an operation stored without an `spm` next clears
 * after four cycles, doing nothing. Not modelled: `spm Z+` (0x95F8), lock and fuse bits
 * (BLBSET, and reading them or the signature through SIGRD with LPM), the SPM-ready interrupt,
 * halting the CPU for a write to the NRWW section. As Arduino's lock bits set them (BLB1 mode 3),
 * the boot section cannot be erased or written, and `spm` outside the boot section does nothing.
 */
import type { CPU } from 'avr8js';

export const SPMCSR = 0x57;
export const RAMPZ = 0x5b;
const SPMEN = 0x01;
const PGERS = 0x02;
const PGWRT = 0x04;
const BLBSET = 0x08;
const RWWSRE = 0x10;
const SIGRD = 0x20;
const RWWSB = 0x40;
const SPMIE = 0x80;
const OP_BITS = SPMEN | PGERS | PGWRT | BLBSET | RWWSRE | SIGRD;
const SPM_OPCODE = 0x95e8;

export interface SelfProgrammingOptions {
  /** CPU clock (Hz), for the page time. */
  readonly freqHz: number;
  /** Page erase and page write time (default 4.5 ms, the datasheet's maximum). */
  readonly pageMs?: number;
  /** Page size in bytes (the 2560: 256). */
  readonly pageBytes?: number;
  /** First byte of the boot section (the Mega's 8 kB: 0x3E000). */
  readonly bootStart?: number;
  /** Called when a page erase or write has changed the flash (byte address of the page). */
  readonly onPageChange?: (pageAddress: number, kind: 'erase' | 'write') => void;
  /** Counters to add to (a board keeps one set across the CPUs its resets rebuild). */
  readonly stats?: SpmStats;
}

export interface SpmStats {
  fills: number;
  erases: number;
  writes: number;
  /** Erases and writes aimed at the protected boot section (ignored). */
  refused: number;
}

/**
 * Adds SPM to `cpu`, whose program memory is the flash: writes change `cpu.progMem` in place (the
 * caller passes the array it rebuilds a CPU from after a reset, so they survive it).
 */
export function attachSelfProgramming(cpu: CPU, options: SelfProgrammingOptions): SpmStats {
  const pageBytes = options.pageBytes ?? 256;
  const pageWords = pageBytes / 2;
  const bootStart = options.bootStart ?? 0x3e000;
  const pageCycles = Math.round(((options.pageMs ?? 4.5) * options.freqHz) / 1000);
  const flash = cpu.progMem;
  const buffer = new Uint16Array(pageWords).fill(0xffff);
  const stats: SpmStats = options.stats ?? { fills: 0, erases: 0, writes: 0, refused: 0 };
  let busy = false;

  const zAddress = () => (cpu.data[RAMPZ]! << 16) | (cpu.data[31]! << 8) | cpu.data[30]!;

  /** Whether the instruction after the one storing to SPMCSR (at pc) is `spm`. */
  const spmFollows = () => {
    const op = cpu.progMem[cpu.pc]!;
    const storeWords = (op & 0xfe0f) === 0x9200 ? 2 : 1; // STS is the one two-word store
    return cpu.progMem[cpu.pc + storeWords] === SPM_OPCODE && cpu.pc * 2 >= bootStart;
  };

  /** Runs a page erase or write: busy for the page time, then `apply`. */
  const timed = (bits: number, page: number, kind: 'erase' | 'write', apply: () => void) => {
    busy = true;
    cpu.data[SPMCSR] = (cpu.data[SPMCSR]! & SPMIE) | RWWSB | bits;
    cpu.addClockEvent(() => {
      apply();
      busy = false;
      cpu.data[SPMCSR] = cpu.data[SPMCSR]! & (SPMIE | RWWSB);
      options.onPageChange?.(page, kind);
    }, pageCycles);
  };

  cpu.writeHooks[SPMCSR] = (value) => {
    if (busy) return true; // SPMCSR holds its operation until the erase or write ends
    const op = value & OP_BITS;
    const keep = (cpu.data[SPMCSR]! & RWWSB) | (value & SPMIE);
    if (!(op & SPMEN) || !spmFollows()) {
      // No operation, or one without its spm: the bits clear after four cycles.
      cpu.data[SPMCSR] = keep | op;
      if (op) cpu.addClockEvent(() => (cpu.data[SPMCSR] = cpu.data[SPMCSR]! & (SPMIE | RWWSB)), 4);
      return true;
    }
    const addr = zAddress();
    const page = addr & ~(pageBytes - 1);
    cpu.data[SPMCSR] = keep;
    switch (op) {
      case SPMEN:
        buffer[(addr >> 1) & (pageWords - 1)] = cpu.data[0]! | (cpu.data[1]! << 8);
        stats.fills++;
        return true;
      case PGERS | SPMEN:
        if (page >= bootStart) {
          stats.refused++;
          return true;
        }
        stats.erases++;
        timed(PGERS | SPMEN, page, 'erase', () => flash.fill(0xffff, page >> 1, (page >> 1) + pageWords));
        return true;
      case PGWRT | SPMEN: {
        const data = buffer.slice();
        buffer.fill(0xffff);
        if (page >= bootStart) {
          stats.refused++;
          return true;
        }
        stats.writes++;
        timed(PGWRT | SPMEN, page, 'write', () => {
          const w = page >> 1;
          for (let i = 0; i < pageWords; i++) flash[w + i] = flash[w + i]! & data[i]!;
        });
        return true;
      }
      case RWWSRE | SPMEN:
        cpu.data[SPMCSR] = keep & ~RWWSB;
        buffer.fill(0xffff);
        return true;
      default:
        // Lock bits and signature reads: not modelled (see above).
        return true;
    }
  };
  return stats;
}
