#include "display.h"
#include "config.h"
#include "calibration.h"
#include "report.h"

// Right-aligned decimal of v in width characters (spaces in front); '#' when it does not fit.
static void put_num(char *out, uint8_t width, int32_t v) {
  char tmp[12];
  uint8_t n = 0;
  bool neg = v < 0;
  uint32_t u = neg ? (uint32_t)(-(v + 1)) + 1u : (uint32_t)v;
  do {
    tmp[n++] = (char)('0' + u % 10);
    u /= 10;
  } while (u);
  if (neg) tmp[n++] = '-';
  for (uint8_t i = 0; i < width; i++) out[i] = ' ';
  if (n > width) {
    for (uint8_t i = 0; i < width; i++) out[i] = '#';
    return;
  }
  for (uint8_t i = 0; i < n; i++) out[width - 1 - i] = tmp[i];
}

void display_format(char out[DISPLAY_COLS * DISPLAY_ROWS], uint8_t state, const int32_t *commanded, bool pen,
                    uint8_t queue_free, uint8_t last_error, bool enabled) {
  for (uint8_t i = 0; i < DISPLAY_COLS * DISPLAY_ROWS; i++) out[i] = ' ';
  const char *name = enabled ? state_name(state) : PSTR("Off");
  for (uint8_t i = 0; i < 5; i++) {
    char c = (char)ARM3R_PGM_BYTE(name + i);
    if (!c) break;
    out[i] = c;
  }
  out[6] = 'Q';
  put_num(out + 7, 2, queue_free);
  if (last_error) {
    out[10] = 'E';
    put_num(out + 11, 2, last_error);
  }
  char *l2 = out + DISPLAY_COLS;
  for (uint8_t j = 0; j < ARM3R_JOINTS; j++) put_num(l2 + 5 * j, 4, div_round(commanded[j], 100));
  l2[15] = pen ? 'D' : 'U';
}
