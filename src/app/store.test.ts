import { describe, expect, it } from 'vitest';
import { createStore } from './store';

describe('createStore', () => {
  it('merges patches and tells listeners the new and previous state', () => {
    const s = createStore({ a: 1, b: 'x' });
    const seen: [number, number][] = [];
    const off = s.subscribe((st, prev) => seen.push([st.a, prev.a]));
    s.set({ a: 2 });
    s.set((st) => ({ a: st.a + 1 }));
    expect(s.get()).toEqual({ a: 3, b: 'x' });
    expect(seen).toEqual([
      [2, 1],
      [3, 2],
    ]);
    off();
    s.set({ a: 9 });
    expect(seen).toHaveLength(2);
  });

  it('does not notify when nothing changed', () => {
    const obj = { v: 1 };
    const s = createStore({ o: obj, n: 1 });
    let calls = 0;
    s.subscribe(() => calls++);
    s.set({ o: obj, n: 1 });
    expect(calls).toBe(0);
    s.set({ o: { v: 1 } });
    expect(calls).toBe(1);
  });
});
