import { describe, expect, it } from 'vitest';
import { PerspectiveCamera, Spherical, Vector3 } from 'three';
import { HOME_TARGET, ORBIT_MAX_POLAR, homeView, orbitControls } from './orbit';

/** A camera as the 3D view makes it: z up. */
function camera(): PerspectiveCamera {
  const c = new PerspectiveCamera(40, 1, 0.5, 500);
  c.up.set(0, 0, 1);
  c.position.set(10, -24, 21);
  return c;
}

/** The polar angle of the camera around the target, from +z (rad). */
function polar(c: PerspectiveCamera): number {
  const t = new Vector3(HOME_TARGET.x, HOME_TARGET.y, HOME_TARGET.z);
  const v = c.position.clone().sub(t);
  // Spherical measures phi from +y: turn z up into y up first.
  return new Spherical().setFromCartesianCoords(v.x, v.z, -v.y).phi;
}

describe('the 3D view orbit', () => {
  it('never goes below the paper: an orbit under the floor is held 5° above it', () => {
    const cam = camera();
    const controls = orbitControls(cam, null);
    // Where a short upward drag used to take the camera: under the floor, looking up.
    cam.position.set(10, -24, -15);
    controls.update();
    expect(cam.position.z).toBeGreaterThan(HOME_TARGET.z);
    expect(polar(cam)).toBeCloseTo(ORBIT_MAX_POLAR, 6);
    // Straight down onto the paper is allowed (a top view).
    cam.position.set(HOME_TARGET.x, HOME_TARGET.y - 1e-6, 40);
    controls.update();
    expect(polar(cam)).toBeLessThan(0.01);
  });

  it('bounds the zoom and comes back to the start view', () => {
    const cam = camera();
    const controls = orbitControls(cam, null);
    homeView(cam, controls, 57);
    const start = cam.position.clone();
    cam.position.set(1000, -2000, 5);
    controls.target.set(30, 30, 0); // panned away
    controls.update();
    expect(cam.position.distanceTo(controls.target)).toBeCloseTo(250, 6);
    homeView(cam, controls, 57);
    expect(cam.position.distanceTo(start)).toBeLessThan(1e-9);
    expect(controls.target.toArray()).toEqual([HOME_TARGET.x, HOME_TARGET.y, HOME_TARGET.z]);
  });
});
