/**
 * The page's state as the scripting API shows it: plain data in the page's units (cm, degrees),
 * read fresh from the App and its link each time (the link's latest status, not the one the page
 * last drew).
 */
import { toDeg, type ArmModel, type JointVector } from '../../src/arm';
import { forward } from '../../src/kinematics';
import type { JobStatus } from '../../src/app/job';
import type { LinkStatus } from '../../src/connection/types';
import type { App } from '../state/app';
import type * as Api from '../public/arm3r-api';

export const toJoints = (q: JointVector | readonly number[]): Api.Joints => [
  toDeg(q[0]!),
  toDeg(q[1]!),
  toDeg(q[2]!),
];

/** The pen pose of joints q (rad) on this arm, in cm and degrees. */
export function toPose(arm: ArmModel, q: JointVector): Api.Pose {
  const p = forward(arm, q);
  return { x: p.x, y: p.y, phi: toDeg(p.phi) };
}

export function jobState(j: JobStatus): Api.JobState {
  return {
    label: j.label,
    kind: j.kind,
    phase: j.phase,
    done: j.done,
    total: j.total,
    fraction: j.total > 0 ? j.done / j.total : 0,
    message: j.message,
  };
}

export function connectionState(app: App, link: LinkStatus): Api.ConnectionState {
  const entry = app.connections.find((e) => e.id === app.state.connectionId);
  return {
    kind: (entry?.id as Api.ConnectionKind | undefined) ?? null,
    label: entry?.label ?? '',
    state: link.state,
    message: link.message,
  };
}

export function apiState(app: App): Api.State {
  const s = app.state;
  const link = app.connection?.status() ?? s.link;
  const q = link.measured ?? s.q;
  const arm = s.arm;
  // The arm's limits are whole degrees turned to radians: back in degrees without the rounding
  // error of the round trip (-120, not -119.99999999999999).
  const clean = (rad: number) => Math.round(toDeg(rad) * 1e9) / 1e9;
  const range = (j: 0 | 1 | 2) => [clean(arm.limits[j][0]), clean(arm.limits[j][1])] as const;
  return {
    connection: connectionState(app, link),
    joints: toJoints(q),
    pose: toPose(arm, q),
    commanded: link.commanded ? toJoints(link.commanded) : null,
    pen: link.pen,
    estop: link.state === 'stopped',
    job: s.job ? jobState(s.job) : null,
    arm: {
      name: arm.name,
      links: [arm.links[0], arm.links[1], arm.links[2]],
      limits: [range(0), range(1), range(2)],
      home: [clean(arm.home[0]), clean(arm.home[1]), clean(arm.home[2])],
    },
  };
}
