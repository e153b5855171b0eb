/**
 * This process's CPU time (process.cpuUsage: user + system), ns. On a shared machine it measures
 * the work, where the wall clock mostly measures the wait for a core.
 */
export function cpuNs(): number {
  const u = process.cpuUsage();
  return (u.user + u.system) * 1000;
}
