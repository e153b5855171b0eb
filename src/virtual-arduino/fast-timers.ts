/**
 * Makes avr8js timers cheap to simulate without changing what they do.
 *
 * avr8js advances a running timer with a clock event every prescaler period (every 8 cycles at
 * prescaler 8): four servo timers then cost more than the CPU itself, and a Mega ran below real
 * time. Between the points where something happens (TCNT reaching an OCRnx, TOP or BOTTOM) nothing
 * observable changes, and avr8js's own `count` already catches up over any number of timer ticks.
 * So each event is scheduled straight at the next such point instead, and writes that move those
 * points (OCRnx, ICRn, TCCRnA) reschedule it. A firmware read of TCNT still catches up exactly
 * (avr8js's read hook counts first). Flags, interrupts and compare-output pins happen on the same
 * timer tick as before; mega2560.test.ts checks pulse widths and interrupt counts against the
 * datasheet arithmetic.
 *
 * It also fixes one avr8js 0.21 gap: in fast PWM, compare output C (OC1C, OC3C, OC4C, OC5C) was
 * cleared at the match but never set again at BOTTOM, so those pins gave no pulses.
 */
import type { AVRTimer, AVRTimerConfig, CPU } from 'avr8js';

/** avr8js's private timer state this relies on (avr8js 0.21). */
interface TimerInternals {
  count: (reschedule?: boolean, external?: boolean) => void;
  readonly TOP: number;
  divider: number;
  lastCycle: number;
  tcnt: number;
  ocrA: number;
  ocrB: number;
  ocrC: number;
  hasOCRC: boolean;
  timerMode: number;
  countingUp: boolean;
  updateDivider: boolean;
  tcntUpdated: boolean;
  compC: number;
  updateCompPin(compValue: number, pinName: 'A' | 'B' | 'C', bottom?: boolean): void;
}

const PHASE_CORRECT = 1;
const FAST_PWM = 3;
const PHASE_FREQUENCY_CORRECT = 4;

/** Timer ticks from TCNT to the next tick where a compare, TOP or BOTTOM event happens (>= 1). */
function ticksToNextEvent(t: TimerInternals): number {
  const top = t.TOP;
  const v = t.tcnt;
  let best = Infinity;
  const consider = (ticks: number) => {
    if (ticks >= 1 && ticks < best) best = ticks;
  };
  const ocrs = t.hasOCRC ? [t.ocrA, t.ocrB, t.ocrC] : [t.ocrA, t.ocrB];
  if (t.timerMode === PHASE_CORRECT || t.timerMode === PHASE_FREQUENCY_CORRECT) {
    if (top <= 0 || v > top) return 1;
    if (t.countingUp) {
      consider(top - v);
      for (const x of ocrs) if (x > v && x <= top) consider(x - v);
    } else {
      consider(v);
      for (const x of ocrs) if (x < v) consider(v - x);
    }
  } else {
    if (v > top) return 1;
    consider(top + 1 - v);
    for (const x of ocrs) if (x > v && x <= top) consider(x - v);
  }
  return best === Infinity ? 1 : best;
}

/** Replaces `timer`'s per-tick clock event by one at its next event; call right after `new AVRTimer`. */
export function skipIdleTimerTicks(cpu: CPU, timer: AVRTimer, config: AVRTimerConfig): void {
  const t = timer as unknown as TimerInternals;
  const original = t.count;
  const count = (reschedule = true, external = false): void => {
    const dividerChange = t.updateDivider;
    // avr8js sets OCnA and OCnB at BOTTOM in fast PWM but forgets OCnC: do it here, after the
    // compare matches of this step, as avr8js orders A and B.
    const ticks = t.divider ? Math.floor((cpu.cycles - t.lastCycle) / t.divider) : external ? 1 : 0;
    const wrapsC =
      t.hasOCRC && t.compC && t.timerMode === FAST_PWM && !t.tcntUpdated && t.tcnt + ticks > t.TOP;
    original(false, external);
    if (wrapsC) t.updateCompPin(t.compC, 'C', true);
    if (!reschedule || dividerChange || !t.divider) return;
    const due = t.lastCycle + ticksToNextEvent(t) * t.divider - cpu.cycles;
    cpu.addClockEvent(count, due);
  };
  t.count = count;
  const reschedule = () => {
    if (t.divider && !t.updateDivider) cpu.updateClockEvent(count, 0);
  };
  const addrs = [config.TCCRA, config.OCRA, config.OCRB];
  if (config.OCRC) addrs.push(config.OCRC);
  if (config.bits === 16) addrs.push(config.ICR);
  for (const addr of addrs) {
    const hook = cpu.writeHooks[addr];
    cpu.writeHooks[addr] = (value, oldValue, a, mask) => {
      // Catch up to now under the old settings, then let the write change them.
      if (t.divider && !t.updateDivider) count(false);
      const r = hook?.(value, oldValue, a, mask);
      reschedule();
      return r;
    };
  }
}
