/**
 * The 3D view's orbit camera (three.js OrbitControls), kept apart from the renderer so its limits
 * can be tested without a DOM or WebGL.
 *
 * z is up (robots are drawn so): OrbitControls measures its polar angle from camera.up, so 0 looks
 * straight down on the paper and pi/2 looks along it. The camera stays above the paper: a short
 * upward drag used to turn the view under the floor, where the arm is seen through the grid from
 * below and nothing but dragging back brings it round. A few degrees above the plane are kept, so
 * the paper never shrinks to a line. Zoom is bounded too (a scroll cannot go into the arm or off
 * into the distance); Reset view (View3D.resetView) brings back the view the page starts with.
 */
import type { PerspectiveCamera } from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

/** Highest polar angle from the z axis, rad: 85°, 5° above the paper. */
export const ORBIT_MAX_POLAR = (85 * Math.PI) / 180;
/** Nearest and farthest the camera gets from the point it orbits, cm. */
export const ORBIT_MIN_DISTANCE = 5;
export const ORBIT_MAX_DISTANCE = 250;

/** The point the camera orbits at start and after Reset view (cm): over the arm's reach. */
export const HOME_TARGET = { x: 4, y: 7, z: 0 } as const;
/** Where the camera looks from at start and after Reset view: a direction from the target. */
export const HOME_DIRECTION = { x: 0.25, y: -0.72, z: 0.65 } as const;

/**
 * Orbit controls for `camera` (whose up must be +z already), listening to `element` when given,
 * with the limits above.
 */
export function orbitControls(camera: PerspectiveCamera, element: HTMLElement | null): OrbitControls {
  const c = new OrbitControls(camera, element);
  c.target.set(HOME_TARGET.x, HOME_TARGET.y, HOME_TARGET.z);
  c.minPolarAngle = 0;
  c.maxPolarAngle = ORBIT_MAX_POLAR;
  c.minDistance = ORBIT_MIN_DISTANCE;
  c.maxDistance = ORBIT_MAX_DISTANCE;
  c.enableDamping = false;
  return c;
}

/**
 * Put the camera at `distance` from the home target along the home direction, looking at it:
 * the start view, and Reset view's.
 */
export function homeView(camera: PerspectiveCamera, controls: OrbitControls, distance: number): void {
  const d = HOME_DIRECTION;
  const n = Math.hypot(d.x, d.y, d.z);
  const t = controls.target.set(HOME_TARGET.x, HOME_TARGET.y, HOME_TARGET.z);
  camera.position.set(t.x + (d.x / n) * distance, t.y + (d.y / n) * distance, t.z + (d.z / n) * distance);
  camera.lookAt(t);
  controls.update();
}
