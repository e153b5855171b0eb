/**
 * The e2e build's entry module: the page (../main.ts), then its test hooks. `vite build --mode
 * e2e` (playwright.config.ts's web server) loads this instead of main.ts (vite.config.ts swaps the
 * page's script for it), so the hooks come only through here: main.ts imports none of them, and
 * the production build, whose entry is main.ts, cannot contain them
 * (./production-build.test.ts looks for them in its scripts).
 *
 * main.ts's module body runs first, to its end (the panels mounted, the first connection asked
 * for); the hooks are installed right after it, before any of its promises continue.
 */
import { app, frameLog, isReady, view2d, writingView } from '../main';
import { installTestHooks } from './index';

installTestHooks({ app, view2d, frames: frameLog, ready: isReady, writing: writingView });
