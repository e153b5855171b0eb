import { describe, expect, it } from 'vitest';
import { manualClock } from '../../test-support/clock';
import { FollowingClock } from './following-clock';

describe('FollowingClock: the e2e link’s clock across the boards it opens', () => {
  it('keeps on from where it was when it switches, never back, and runs each timer on its own clock', () => {
    const a = manualClock(5000);
    const b = manualClock(100); // a board powered up later: its time starts low
    const f = new FollowingClock(a);
    expect(f.now()).toBe(0);
    a.advance(300);
    expect(f.now()).toBe(300);
    const fired: string[] = [];
    f.setTimeout(() => fired.push('on a'), 200);
    f.follow(b);
    expect(f.now()).toBe(300); // no jump either way
    b.advance(50);
    expect(f.now()).toBe(350);
    f.setTimeout(() => fired.push('on b'), 100);
    b.advance(100);
    expect(fired).toEqual(['on b']); // a's timer waits for a's time
    a.advance(200);
    expect(fired).toEqual(['on b', 'on a']);
    const h = f.setTimeout(() => fired.push('cleared'), 10);
    f.clearTimeout(h);
    b.advance(20);
    expect(fired).toEqual(['on b', 'on a']);
    f.follow(a); // back on a, which ran on meanwhile: its time is taken up from here
    expect(f.now()).toBe(470);
  });
});
