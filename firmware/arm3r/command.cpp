#include "command.h"
#include "error.h"

struct OpInfo {
  char w0, w1;        // command word: one letter, or '$' and an optional letter
  uint8_t min, max;   // allowed field counts
};

// Indexed by Op.
static const OpInfo OPS[OP_COUNT] PROGMEM = {
    {'S', 0, 4, 5}, {'M', 0, 3, 4}, {'U', 0, 0, 0}, {'D', 0, 0, 0}, {'$', 0, 0, 0},
    {'$', 'P', 0, 1}, {'$', 'E', 1, 1}, {'$', 'X', 0, 0}, {'$', 'I', 0, 0}, {'$', 'C', 0, 5},
    {'$', 'T', 8, 8}, {'$', 'F', 3, 3}, {'$', 'L', 0, 4}, {'$', 'S', 0, 0}, {'$', 'R', 0, 0},
};

static const char WORDS[OP_COUNT][3] PROGMEM = {"S",  "M",  "U",  "D",  "$",  "$P", "$E", "$X",
                                                "$I", "$C", "$T", "$F", "$L", "$S", "$R"};

const char *command_word(uint8_t op) { return op < OP_COUNT ? WORDS[op] : WORDS[0]; }

static char upper(char c) { return (c >= 'a' && c <= 'z') ? (char)(c - 'a' + 'A') : c; }

// Decimal integer, optional sign, at most 9 digits (so it always fits an int32).
static bool parse_int(const char *s, uint8_t len, int32_t *out) {
  uint8_t i = 0;
  bool neg = false;
  if (i < len && (s[i] == '-' || s[i] == '+')) {
    neg = s[i] == '-';
    i++;
  }
  if (i >= len || len - i > 9) return false;
  int32_t v = 0;
  for (; i < len; i++) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
  }
  *out = neg ? -v : v;
  return true;
}

uint8_t command_parse(const char *body, uint8_t len, Command *out) {
  out->op = OP_COUNT;
  out->nargs = 0;
  uint8_t i = 0;
  while (i < len && body[i] == ' ') i++;
  uint8_t start = i;
  while (i < len && body[i] != ' ') i++;
  uint8_t wlen = (uint8_t)(i - start);
  if (wlen == 0 || wlen > 2) return ERR_UNKNOWN;
  char w0 = upper(body[start]);
  char w1 = wlen == 2 ? upper(body[start + 1]) : 0;
  uint8_t op = 0;
  for (; op < OP_COUNT; op++) {
    if ((char)ARM3R_PGM_BYTE(&OPS[op].w0) == w0 && (char)ARM3R_PGM_BYTE(&OPS[op].w1) == w1) break;
  }
  if (op == OP_COUNT) return ERR_UNKNOWN;

  uint8_t n = 0;
  for (;;) {
    while (i < len && body[i] == ' ') i++;
    if (i >= len) break;
    uint8_t fs = i;
    while (i < len && body[i] != ' ') i++;
    if (n >= COMMAND_MAX_ARGS) return ERR_FIELDS;
    if (!parse_int(body + fs, (uint8_t)(i - fs), &out->arg[n])) return ERR_NUMBER;
    n++;
  }
  uint8_t mn = ARM3R_PGM_BYTE(&OPS[op].min), mx = ARM3R_PGM_BYTE(&OPS[op].max);
  if (n < mn || n > mx) return ERR_FIELDS;
  // $C takes 0 fields, 5 for a joint (j offset dir uspd center) or 4 for the pen (4 up down settle);
  // $L takes 0 or 4.
  if (op == OP_CAL && !(n == 0 || n == 4 || n == 5)) return ERR_FIELDS;
  if (op == OP_LIMITS && !(n == 0 || n == 4)) return ERR_FIELDS;
  out->op = op;
  out->nargs = n;
  return ERR_NONE;
}
