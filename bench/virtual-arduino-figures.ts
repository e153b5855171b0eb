/**
 * Figures of the Arm3R firmware running in the Virtual Arduino (avr8js, Node), printed as a
 * Markdown table: `npx tsx bench/virtual-arduino-figures.ts` (builds the firmware with make).
 *
 * - simulated MHz: the ATmega2560 at 16 MHz is real time (1.0x);
 * - sustained setpoint rate at 115200 baud: a stream of `S` lines sent as fast as the protocol's
 *   flow control allows (128 unanswered bytes), every line answered `ok`, none rejected, no
 *   receive overrun; at the page's 100/s (`$P 10`) the queue must never run dry;
 * - command-to-pulse latency: from the host writing the first byte of a setpoint line to the
 *   rising edge of the first servo pulse that carries the new angle, at random phases of the
 *   20 ms servo frame;
 * - main-loop time: the firmware's own `[LOOP:avg max load]` from `$I`, and measured on the CPU
 *   (cycles between entries of app_loop, share of cycles in interrupt handlers; tools/cpu-profile.ts).
 */
import { cpus, loadavg } from 'node:os';
import { buildFixture } from '../test-support/virtual-arduino/avr-fixtures/build';
import { buildFirmware, firmwareHexPath } from '../tools/firmware-image';
import { elfFunctions, profileCpu, type CpuProfile } from '../tools/cpu-profile';
import { boot, settle, type Board } from '../test-support/virtual-arduino/firmware-session';
import { VirtualMega } from '../src/virtual-arduino/virtual-mega';

const WIRE_BYTES_PER_S = 11_520;
const rows: [string, string, string, string][] = [];
const row = (figure: string, value: string, target: string, meets: boolean | null) =>
  rows.push([figure, value, target, meets === null ? '—' : meets ? '✓' : '✗']);

/**
 * Simulated MHz over `work`, by wall clock and by this process's CPU time (the second is the
 * figure on a machine busy with other work, where the wall clock undercounts).
 */
function speed(vm: VirtualMega, work: () => void): { wall: number; cpu: number } {
  const c0 = vm.cycles;
  const t0 = performance.now();
  const u0 = process.cpuUsage();
  work();
  const u = process.cpuUsage(u0);
  const cycles = vm.cycles - c0;
  return { wall: cycles / ((performance.now() - t0) * 1000), cpu: cycles / (u.user + u.system) };
}
const fmtSpeed = (s: { wall: number; cpu: number }) =>
  `${s.wall.toFixed(1)} MHz wall, ${s.cpu.toFixed(1)} MHz per CPU-second (${(s.cpu / 16).toFixed(2)}x real time)`;

const hex = buildFirmware();

// 1. Speed.
{
  const pwm = new VirtualMega(buildFixture('pwm'));
  pwm.runMs(100);
  const m = speed(pwm, () => pwm.runMs(2000));
  row('simulated speed, 12-channel servo PWM fixture', fmtSpeed(m), '≥ 16 MHz', m.cpu >= 16);
  const b = boot(hex);
  b.rig.vm.runMs(200);
  const idle = speed(b.rig.vm, () => b.rig.vm.runMs(2000));
  row('simulated speed, Arm3R firmware idle (servos, pots, LCD)', fmtSpeed(idle), '≥ 16 MHz', idle.cpu >= 16);
}

function stream(
  b: Board,
  lines: string[],
): { rate: number; bytesPerS: number; minQ: number; maxQ: number; errors: number; overruns: number } {
  let minQ = Infinity;
  let maxQ = -Infinity;
  let seen = 0;
  const off = b.host.onReply((r) => {
    const m = /^ok N\d+ Q(\d+)/.exec(r.text);
    if (m && ++seen > 40) {
      // After the queue has filled: does it ever run dry before the stream ends?
      minQ = Math.min(minQ, Number(m[1]));
      maxQ = Math.max(maxQ, Number(m[1]));
    }
  });
  const res = b.host.stream(lines, 20_000, 100);
  off();
  return {
    rate: res.linesPerS,
    bytesPerS: res.bytesPerS,
    minQ,
    maxQ,
    errors: res.errors.length,
    overruns: b.rig.vm.serial.stats.overruns,
  };
}

const sine = (n: number, ms: string) =>
  Array.from(
    { length: n },
    (_, i) => `S ${Math.round(9000 + 2000 * Math.sin((2 * Math.PI * i) / n))} -9000 9000 0${ms}`,
  );

// 2. Sustained setpoint rate.
{
  const b = boot(hex);
  settle(b, [1500, 1500, 1500, 1200], 500);
  b.host.ok('$P 5');
  let s!: ReturnType<typeof stream>;
  const sp = speed(b.rig.vm, () => (s = stream(b, sine(600, ' 1'))));
  row(
    'max sustained setpoint rate (1 ms setpoints, link-bound)',
    `${s.rate.toFixed(0)} /s, ${s.errors} rejected, ${s.overruns} overruns`,
    '≥ 100 /s',
    s.rate >= 100 && s.errors === 0 && s.overruns === 0,
  );
  row(
    '  wire use at that rate',
    `${s.bytesPerS.toFixed(0)} B/s = ${((100 * s.bytesPerS) / WIRE_BYTES_PER_S).toFixed(0)}% of 11,520 B/s`,
    '—',
    null,
  );
  row('  simulated speed while streaming', fmtSpeed(sp), '≥ 16 MHz', sp.cpu >= 16);
}
{
  const b = boot(hex);
  settle(b, [1500, 1500, 1500, 1200], 500);
  b.host.ok('$P 10');
  const s = stream(b, sine(500, ''));
  row(
    'stream at 100 setpoints/s ($P 10, 5 s)',
    `${s.rate.toFixed(1)} /s, queue free ${s.minQ}..${s.maxQ} of 32 (never empty), ${s.errors} rejected`,
    'no drop',
    s.errors === 0 && s.overruns === 0 && s.maxQ < 32,
  );
  row(
    '  wire use at 100/s',
    `${s.bytesPerS.toFixed(0)} B/s = ${((100 * s.bytesPerS) / WIRE_BYTES_PER_S).toFixed(0)}% of 11,520 B/s`,
    '—',
    null,
  );
  const info = b.host.command('$I').data.map((r) => r.text);
  const loop = info.find((t) => t.startsWith('[LOOP:'));
  const m = loop && /\[LOOP:(\d+) (\d+)(?: (\d+))?\]/.exec(loop);
  if (m)
    row(
      'main loop while streaming (firmware $I)',
      `avg ${m[1]} us (${Number(m[1]) * 16} cycles), max ${m[2]} us${m[3] ? `, load ${Number(m[3]) / 10}%` : ''}`,
      '—',
      null,
    );
}

// 3. Command-to-pulse latency.
{
  const b = boot(hex);
  settle(b, [1500, 1500, 1500, 1200], 500);
  const vm = b.rig.vm;
  let seed = 12345;
  const rand = () => (seed = (seed * 1103515245 + 12345) & 0x7fffffff) / 0x80000000;
  const fromFirst: number[] = [];
  const fromLast: number[] = [];
  let target = 9000;
  for (let k = 0; k < 24; k++) {
    vm.runMs(rand() * 20);
    const before = b.rig.pulses.last(11)!.widthUs;
    target = target === 9000 ? 9300 : 9000; // +-3 degrees: 30 us, within one frame's slew
    const line = `S ${target} -9000 9000 0 1`;
    const sent = vm.cycles;
    let changed: number | null = null;
    const off = b.rig.pulses.onPulse((p) => {
      if (changed === null && p.pin === 11 && Math.abs(p.widthUs - before) > 1) changed = p.riseCycle;
    });
    const { reply } = b.host.command(line);
    vm.runUntil(() => changed !== null, 200);
    off();
    const bytes = line.length + 12; // "N<n> " + "*XXXX" + LF, about
    fromFirst.push((changed! - sent) / 16_000);
    fromLast.push((changed! - sent) / 16_000 - (bytes * 1e3) / WIRE_BYTES_PER_S);
    void reply;
    vm.runMs(60);
  }
  const stats = (xs: number[]) => {
    const s = [...xs].sort((a, b) => a - b);
    return { mean: s.reduce((a, b) => a + b, 0) / s.length, max: s[s.length - 1]!, min: s[0]! };
  };
  const a = stats(fromFirst);
  const z = stats(fromLast);
  row(
    'command-to-pulse latency, from first byte sent',
    `mean ${a.mean.toFixed(1)} ms, ${a.min.toFixed(1)}..${a.max.toFixed(1)} ms`,
    '≤ 25 ms',
    a.max <= 25,
  );
  row(
    '  from the line fully received',
    `mean ${z.mean.toFixed(1)} ms, ${z.min.toFixed(1)}..${z.max.toFixed(1)} ms`,
    '—',
    null,
  );
  b.rig.vm.runMs(1000);
  const loop = b.host.command('$I').data.find((r) => r.text.startsWith('[LOOP:'))?.text;
  const m = loop && /\[LOOP:(\d+) (\d+)(?: (\d+))?\]/.exec(loop);
  if (m)
    row(
      'main loop idle (firmware $I)',
      `avg ${m[1]} us (${Number(m[1]) * 16} cycles), max ${m[2]} us${m[3] ? `, load ${Number(m[3]) / 10}%` : ''}`,
      '—',
      null,
    );
}

// 4. Main-loop period and interrupt share, measured on the CPU (the ELF's symbols).
{
  const syms = elfFunctions(firmwareHexPath().replace(/\.hex$/, '.elf'));
  const FRAME = 320_000; // cycles in a 20 ms servo frame
  const show = (what: string, p: CpuProfile) => {
    row(
      `main loop period, ${what} (cycles between app_loop entries)`,
      `mean ${p.loop.mean.toFixed(0)} (${(p.loop.mean / 16).toFixed(0)} us), p99 ${p.loop.p99}, max ${p.loop.max} (${((100 * p.loop.max) / FRAME).toFixed(1)}% of a frame)`,
      '—',
      null,
    );
    row(`  interrupt handlers, ${what}`, `${(100 * p.isrShare).toFixed(2)}% of the CPU`, '—', null);
  };
  const b = boot(hex);
  settle(b, [1500, 1500, 1500, 1200], 500);
  show('idle', profileCpu(b.rig.vm, syms, 'app_loop', 16_000_000));
  b.host.ok('$P 10');
  const lines = sine(150, '');
  let sent = 0;
  const feed = () => {
    while (sent < lines.length && b.host.fits(lines[sent]!)) b.host.send(lines[sent++]!);
  };
  show('streaming 100/s', profileCpu(b.rig.vm, syms, 'app_loop', 16_000_000, feed));
}

console.log(
  `\n\`npx tsx bench/virtual-arduino-figures.ts\` — Node ${process.version}, ${cpus()[0]?.model ?? 'unknown CPU'} (${cpus().length} cores), load average ${loadavg()[0]!.toFixed(1)}\n`,
);
console.log('| figure | value | target | meets |');
console.log('|---|---|---|:---:|');
for (const r of rows) console.log(`| ${r.join(' | ')} |`);
