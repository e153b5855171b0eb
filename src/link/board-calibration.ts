/**
 * A board's calibration as a typed capability (Connection.calibration): `$C` to read and write a
 * joint's output calibration, `$S` to store it, `$R` to restore the defaults (docs/protocol.md
 * 5.4), each line built by src/protocol and its answer read by its parser.
 */
import type { CalibrationAccess } from '../connection/types';
import {
  commandBody,
  getCalibration,
  parseCalibrationData,
  restoreDefaults,
  save,
  setJointCalibration,
  type JointCalibrationData,
} from '../protocol';

/** What the calibration needs of its connection. */
export interface CalibrationHost {
  /** Sends a command line; resolves with its data lines, rejects with the board's refusal. */
  command(body: string): Promise<readonly string[]>;
  /** Sends a line that changes the board's limits (`$R`): they are asked again after it. */
  changingLimits(send: () => Promise<readonly string[]>): Promise<readonly string[]>;
  /** The calibration in use is (un)saved now. */
  changed(unsaved: boolean): void;
}

export function boardCalibration(host: CalibrationHost): CalibrationAccess {
  return {
    read: async (): Promise<readonly JointCalibrationData[]> => {
      const data = await host.command(commandBody(getCalibration()));
      const joints = data.map(parseCalibrationData).filter((c) => c !== null);
      if (joints.length !== 3 || new Set(joints.map((c) => c.joint)).size !== 3)
        throw new Error(
          `The board's calibration could not be read: its answer to $C had ${joints.length} valid joint lines of the 3 expected.`,
        );
      return joints.sort((a, b) => a.joint - b.joint);
    },
    write: async (joint, c) => {
      await host.command(commandBody(setJointCalibration(joint, c)));
      host.changed(true);
    },
    save: async () => {
      await host.command(commandBody(save()));
      host.changed(false);
    },
    restore: async () => {
      await host.changingLimits(() => host.command(commandBody(restoreDefaults())));
      host.changed(true);
    },
  };
}
