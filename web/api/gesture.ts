/**
 * A real arm moves only after a person asked for it (issue 16, section 2). Any script in the page
 * can call window.arm3r: a snippet pasted into the console, an extension, a timer left running. On
 * a link to real hardware (a ConnectionEntry with `realArm`: the USB cable) a script's connect,
 * and its first move on each link it did not open itself with one, need a person's gesture at the
 * call: the browser's transient user activation (navigator.userActivation.isActive), which a click
 * or key press in the page gives for a few seconds, and so do a command typed in the browser's
 * console and Playwright's page.evaluate (both run with a user gesture). A timer, a promise chain
 * or an extension's code started without one gets a refusal that says what to do, and nothing is
 * opened or sent.
 *
 * Why a gesture and not a switch a script sets (a URL parameter, a stored setting): whatever a
 * script in the page can set, the script the rule is against can set too. A gesture is the one
 * thing in the page that only a person (or a test driver acting as one) gives.
 *
 * The simulated arm and the Virtual Arduino move nothing real: scripts drive them without one.
 */

/** Whether a person has just acted in the page (a click, a key, the console), per the browser. */
export function personActed(): boolean {
  const nav = typeof navigator === 'undefined' ? undefined : navigator;
  return (nav as { userActivation?: { isActive?: boolean } } | undefined)?.userActivation?.isActive === true;
}

/** What to do, when a script's call on a real arm came without a person's gesture. */
export function realArmRefusal(call: string, label: string): string {
  const how =
    'make the call from a click handler or type it in the browser’s console (Playwright’s page.evaluate counts as one); to try a script with no one there, use the Virtual Arduino';
  return call === 'connect'
    ? `connect: ${label} drives a real arm, so a script may open it only right after a person clicked or pressed a key in the page: ${how}. Nothing was opened.`
    : `${call}: the arm on ${label} is real, so a script’s first move on it must come right after a person clicked or pressed a key in the page: ${how}. Nothing was sent.`;
}
