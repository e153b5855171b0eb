// Command syntax: the command word and its integer fields (docs/protocol.md section 5).
// Pure: checks the syntax and the number of fields; ranges are checked by the protocol, which
// knows the limits.
#ifndef ARM3R_COMMAND_H
#define ARM3R_COMMAND_H

#include "platform.h"

enum Op : uint8_t {
  OP_SETPOINT,  // S a1 a2 a3 pen [ms]
  OP_MOVE,      // M a1 a2 a3 [speed]
  OP_PEN_UP,    // U
  OP_PEN_DOWN,  // D
  OP_HELP,      // $
  OP_PERIOD,    // $P [ms]
  OP_ENABLE,    // $E 0|1
  OP_CLEAR,     // $X
  OP_INFO,      // $I
  OP_CAL,       // $C [j ...]
  OP_TABLE,     // $T j c1..c7
  OP_FEEDBACK,  // $F j lo hi
  OP_LIMITS,    // $L [j min max vmax]
  OP_SAVE,      // $S
  OP_RESTORE,   // $R
  OP_COUNT
};

#define COMMAND_MAX_ARGS 8

struct Command {
  uint8_t op;
  uint8_t nargs;
  int32_t arg[COMMAND_MAX_ARGS];
};

// Parses a command body. Returns ERR_NONE, ERR_UNKNOWN, ERR_NUMBER or ERR_FIELDS.
uint8_t command_parse(const char *body, uint8_t len, Command *out);

// The command word of op, as the canonical form writes it ("S", "$P"); PROGMEM.
const char *command_word(uint8_t op);

#endif
