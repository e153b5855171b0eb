// Line framing: the optional "N<n> " prefix and "*<crc>" suffix of a received line
// (docs/protocol.md section 2). Pure: no state, no sequencing (that is the protocol's job).
#ifndef ARM3R_FRAME_H
#define ARM3R_FRAME_H

#include "platform.h"

struct Frame {
  bool numbered;
  uint32_t n;
  bool checked;      // carried a checksum, and it matched
  const char *body;  // the command, without prefix and suffix
  uint8_t body_len;
};

// Splits and checks `line` (len bytes, no line end). Returns ERR_NONE or a transmission error code
// (ERR_CHECKSUM, ERR_NO_CHECKSUM) or ERR_NUMBER for a malformed line number in a checked line.
uint8_t frame_parse(const char *line, uint8_t len, Frame *out);

#endif
