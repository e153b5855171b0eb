/** Export of planned trajectories (CSV for MATLAB and spreadsheets). */
export { trajectoryCsv, csvHeader, csvFileName } from './csv';
export type { CsvOptions, AngleUnit } from './csv';
