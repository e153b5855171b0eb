/**
 * The Chromium that the e2e tests (playwright.config.ts) and the browser benchmarks
 * (bench/layout-figures.ts) launch, so both measure the same browser with the same flags.
 *
 * Playwright cannot download its own browser on machines without internet access, so the system
 * Chromium is used when it is there (Debian's /usr/bin/chromium), ARM3R_CHROMIUM when set, and
 * Playwright's own otherwise.
 */
import { existsSync } from 'node:fs';
import type { LaunchOptions } from '@playwright/test';

const systemChromium = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => existsSync(p));

/** The browser to launch, or undefined for Playwright's own. */
const executable: string | undefined = process.env.ARM3R_CHROMIUM ?? systemChromium;

export const chromiumLaunchOptions: LaunchOptions = {
  ...(executable ? { executablePath: executable } : {}),
  // A machine without a usable GPU, as Chrome runs on one: WebGL on SwiftShader (the 3D view), the
  // page composited in software. Headless Chromium's default here composites through SwiftShader
  // as well, which cost 60-100 ms of SwapBuffers per frame on two cores and capped every
  // animation at 10-16 fps whatever the page drew. QUIC off, as the field notes (section 3) have it
  // for Debian's Chromium.
  args: [
    '--disable-quic',
    '--enable-unsafe-swiftshader',
    '--use-angle=swiftshader',
    '--disable-gpu-compositing',
  ],
};
