// Display content: what the 16x2 LCD shows, as text. Pure.
//   line 1: state, queue free, last error   "Run   Q27 E24   "
//   line 2: commanded angles (degrees) and the pen   "  90  -45   30 D"
#ifndef ARM3R_DISPLAY_H
#define ARM3R_DISPLAY_H

#include "platform.h"

#define DISPLAY_COLS 16
#define DISPLAY_ROWS 2

// Writes exactly 32 characters (no terminator) to out.
void display_format(char out[DISPLAY_COLS * DISPLAY_ROWS], uint8_t state, const int32_t *commanded, bool pen,
                    uint8_t queue_free, uint8_t last_error, bool enabled);

#endif
