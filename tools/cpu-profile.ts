/**
 * Where a firmware's CPU time goes, measured in the simulation with the ELF's symbol table:
 * the main loop's period (cycles from one entry of a function to the next) and the share of
 * cycles spent in interrupt handlers (`__vector_N`). Steps the CPU one instruction at a time,
 * so it is slower than VirtualMega.runCycles; for figures, not for tests of behaviour.
 */
import { execFileSync } from 'node:child_process';
import { avrInstruction } from 'avr8js';
import type { VirtualMega } from '../src/virtual-arduino/virtual-mega';

export interface ElfSymbol {
  readonly name: string;
  /** Byte address in flash. */
  readonly address: number;
  readonly size: number;
}

/** Function symbols of an AVR ELF file (avr-nm -S -C). */
export function elfFunctions(elfPath: string): ElfSymbol[] {
  const out = execFileSync('avr-nm', ['-S', '-C', elfPath], { encoding: 'utf8' });
  const syms: ElfSymbol[] = [];
  for (const line of out.split('\n')) {
    const m = /^([0-9a-f]+) ([0-9a-f]+) [TtW] (.+)$/.exec(line);
    if (m) syms.push({ address: parseInt(m[1]!, 16), size: parseInt(m[2]!, 16), name: m[3]! });
  }
  return syms;
}

export interface CpuProfile {
  readonly cycles: number;
  /** Cycles between successive entries of the loop function. */
  readonly loop: {
    readonly count: number;
    readonly mean: number;
    readonly p99: number;
    readonly max: number;
  };
  /** Fraction of cycles spent inside interrupt handlers. */
  readonly isrShare: number;
  /** Cycles per interrupt handler name. */
  readonly isrCycles: Record<string, number>;
}

/**
 * Runs `vm` for `cycles`, profiling the loop function `loopName` and the `__vector_N` handlers;
 * `every(cycles)` is called each `everyCycles` (a host feeding the serial link, say).
 */
export function profileCpu(
  vm: VirtualMega,
  syms: readonly ElfSymbol[],
  loopName: string,
  cycles: number,
  every?: () => void,
  everyCycles = 1600,
): CpuProfile {
  const loop = syms.find((s) => s.name === loopName || s.name.startsWith(`${loopName}(`));
  if (!loop) throw new Error(`no function ${loopName} in the symbol table`);
  const loopWord = loop.address / 2;
  const isrs = syms.filter((s) => /^__vector_\d+$/.test(s.name) && s.size > 0);
  // Word address -> handler index, for the handlers' code ranges.
  const owner = new Map<number, number>();
  isrs.forEach((s, i) => {
    for (let a = s.address; a < s.address + s.size; a += 2) owner.set(a / 2, i);
  });
  const isrCycles = new Array<number>(isrs.length).fill(0);
  const periods: number[] = [];
  const cpu = vm.cpu;
  const end = cpu.cycles + cycles;
  let lastEntry = -1;
  let isr = 0;
  let nextCall = cpu.cycles + everyCycles;
  while (cpu.cycles < end) {
    if (every && cpu.cycles >= nextCall) {
      nextCall += everyCycles;
      every();
    }
    const pc = cpu.pc;
    if (pc === loopWord) {
      if (lastEntry >= 0) periods.push(cpu.cycles - lastEntry);
      lastEntry = cpu.cycles;
    }
    const before = cpu.cycles;
    avrInstruction(cpu);
    cpu.tick();
    const i = owner.get(pc);
    if (i !== undefined) {
      isrCycles[i]! += cpu.cycles - before;
      isr += cpu.cycles - before;
    }
  }
  periods.sort((a, b) => a - b);
  const mean = periods.reduce((a, b) => a + b, 0) / Math.max(1, periods.length);
  return {
    cycles,
    loop: {
      count: periods.length,
      mean,
      p99: periods[Math.floor(periods.length * 0.99)] ?? 0,
      max: periods[periods.length - 1] ?? 0,
    },
    isrShare: isr / cycles,
    isrCycles: Object.fromEntries(isrs.map((s, i) => [s.name, isrCycles[i]!])),
  };
}
