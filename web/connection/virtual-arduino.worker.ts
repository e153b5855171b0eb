/**
 * The Virtual Arduino's worker: the Arm3R firmware in avr8js, paced to real time
 * (src/virtual-arduino/worker.ts does the work).
 */
import { serveBoard, type BoardScope } from '../../src/virtual-arduino/worker';

serveBoard(self as unknown as BoardScope);
