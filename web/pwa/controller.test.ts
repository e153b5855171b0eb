import { describe, expect, it } from 'vitest';
import { UpdateController } from './controller';

function setup(busy: string | null = null) {
  const t = { busy, applied: 0, fail: false };
  const ctrl = new UpdateController({
    busyWith: () => t.busy,
    apply: () => {
      t.applied++;
      return t.fail ? Promise.reject(new Error('gone')) : Promise.resolve();
    },
  });
  return { t, ctrl };
}

describe('the update rule (web/pwa/controller.ts)', () => {
  it('1-2: shows nothing until a version is ready, then offers it and never applies it by itself', () => {
    const { t, ctrl } = setup();
    expect(ctrl.view).toEqual({ kind: 'none' });
    ctrl.reload();
    expect(t.applied).toBe(0);
    ctrl.offer();
    expect(ctrl.view).toEqual({ kind: 'offered' });
    ctrl.recheck();
    expect(t.applied).toBe(0);
  });

  it('3: a reload asked while nothing runs is applied at once', () => {
    const { t, ctrl } = setup();
    ctrl.offer();
    ctrl.reload();
    expect(ctrl.view).toEqual({ kind: 'applying' });
    expect(t.applied).toBe(1);
  });

  it('4: a reload asked during a flash waits, says what for, and goes ahead when it has ended', () => {
    const { t, ctrl } = setup('a flash');
    ctrl.offer();
    ctrl.reload();
    expect(ctrl.view).toEqual({ kind: 'waiting', busyWith: 'a flash' });
    t.busy = 'a move';
    ctrl.recheck();
    expect(ctrl.view).toEqual({ kind: 'waiting', busyWith: 'a move' });
    expect(t.applied).toBe(0);
    t.busy = null;
    ctrl.recheck();
    expect(t.applied).toBe(1);
    expect(ctrl.view.kind).toBe('applying');
  });

  it('5: "later" folds the offer away, and a failed hand-over offers again', async () => {
    const { t, ctrl } = setup();
    ctrl.offer();
    ctrl.later();
    expect(ctrl.view).toEqual({ kind: 'later' });
    t.fail = true;
    ctrl.reload();
    await Promise.resolve();
    await Promise.resolve();
    expect(ctrl.view).toEqual({ kind: 'offered' });
  });
});
