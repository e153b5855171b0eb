// Test support: the shared vectors file, and a rig that runs the protocol layer as the firmware's
// main loop does (lines, real-time bytes, servo frames, the watchdog clock).
#ifndef ARM3R_SESSION_H
#define ARM3R_SESSION_H

#include <string>
#include <vector>

#include "fake_hal.h"
#include "lineio.h"

struct Vector {
  std::string kind;
  std::vector<std::string> fields;
  int line;  // in the file, for messages
};

std::vector<Vector> read_vectors();

// "n=12 S 9000 -4500 3000 1" or "error=21": the frame and command syntax of a received line.
std::string canonical_parse(const std::string &raw);

struct Rig {
  Settings settings;
  Motion motion;
  FakeHal hal;
  Writer writer;
  Protocol protocol;
  uint32_t now = 0;
  bool pending = false;
  std::string pending_line;
  uint8_t pending_err = 0;
  bool pending_before_cancel = false;  // a cancel byte arrived while it waited

  Rig();
  void boot();  // banner and the settings message, as app_setup writes them
  void send(const std::string &line, uint8_t rx_err = 0);
  void realtime(char b);
  // Bytes on the wire (C escapes \n \r \\ \xHH) through the receive path: the real-time filter
  // and the ring as the UART interrupt runs them, all before the main loop takes any, then the
  // line assembler and the protocol.
  void wire(const std::string &escaped);
  void frames(int n);
  std::vector<std::string> take_output();  // complete lines written so far, without '\n'

 private:
  void try_pending();
  RxFilter filter;
  RxRing ring;
  LineAssembler assembler;
};

#endif
