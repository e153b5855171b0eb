/** Export of planned trajectories and motion plans (CSV for MATLAB and spreadsheets). */
export { trajectoryCsv, csvHeader, csvFileName } from './csv';
export type { CsvOptions, AngleUnit } from './csv';
export { setpointsCsv, setpointsHeader } from './setpoints';
