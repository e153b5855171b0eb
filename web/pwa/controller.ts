/**
 * When a new version of the page may take over: the update rule, DOM-free (its view is
 * web/pwa/view.ts, its wiring web/pwa/index.ts).
 *
 * The service worker installs a new version in the background and then waits (tools/pwa.ts). The
 * page never swaps under a lesson: it says a new version is ready and offers to reload; a reload
 * the user asks for while a move, a program or a flash is running waits until that work has
 * ended (a flash cut short leaves a board without a program; a move cut short leaves the arm where
 * it stopped). Numbered cases, in order:
 *
 *   1. No new version: nothing is shown.
 *   2. A new version is ready: offered ("Reload"), never applied by itself.
 *   3. Reload asked, nothing running: applied now (the new worker takes over and the page reloads).
 *   4. Reload asked while something runs: "waiting", saying what for; applied when it has ended
 *      (the owner calls `recheck()` when the page's activity changes).
 *   5. "Later": the offer is folded away until the next page load (the new version is then used,
 *      as the browser does by itself once every tab of the old one is closed).
 */

export type UpdateView =
  | { readonly kind: 'none' }
  | { readonly kind: 'offered' }
  | { readonly kind: 'waiting'; readonly busyWith: string }
  | { readonly kind: 'applying' }
  | { readonly kind: 'later' };

export interface UpdateTarget {
  /** What is running that a reload would cut short ("a move", "a flash"), or null. */
  busyWith(): string | null;
  /** Hands over to the new version (the page reloads). */
  apply(): Promise<void>;
}

export class UpdateController {
  private view_: UpdateView = { kind: 'none' };
  private readonly listeners = new Set<(v: UpdateView) => void>();

  constructor(private readonly target: UpdateTarget) {}

  get view(): UpdateView {
    return this.view_;
  }

  subscribe(fn: (v: UpdateView) => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  /** Case 2: the service worker has a new version waiting. */
  offer(): void {
    if (this.view_.kind === 'none') this.set({ kind: 'offered' });
  }

  /** Cases 3 and 4: the user asked for the new version. */
  reload(): void {
    if (this.view_.kind === 'none' || this.view_.kind === 'applying') return;
    const busy = this.target.busyWith();
    if (busy) this.set({ kind: 'waiting', busyWith: busy });
    else this.applyNow();
  }

  /** Case 5. */
  later(): void {
    if (this.view_.kind === 'offered' || this.view_.kind === 'waiting') this.set({ kind: 'later' });
  }

  /** Case 4: the page's activity changed; a waiting reload goes ahead once nothing runs. */
  recheck(): void {
    if (this.view_.kind !== 'waiting') return;
    const busy = this.target.busyWith();
    if (!busy) this.applyNow();
    else if (busy !== this.view_.busyWith) this.set({ kind: 'waiting', busyWith: busy });
  }

  private applyNow(): void {
    this.set({ kind: 'applying' });
    // A failed hand-over (the worker went away) leaves the old version running: offer again.
    this.target.apply().catch(() => this.set({ kind: 'offered' }));
  }

  private set(v: UpdateView): void {
    this.view_ = v;
    for (const l of [...this.listeners]) l(v);
  }
}
