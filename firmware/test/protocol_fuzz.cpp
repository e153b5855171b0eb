// libFuzzer target: arbitrary bytes through the receive path (real-time filter, receive ring,
// line assembler, frame and command parser, protocol) with servo frames and main-loop turns in
// between. Checks the invariants that matter whatever arrives: no crash or undefined behaviour (ASan, UBSan), the command stays within
// the joint limits, exactly one reply per completed line.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "lineio.h"
#include "session.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  Rig rig;
  RxFilter filter;
  filter.init();
  RxRing ring;
  ring.init();
  LineAssembler line;
  line.init();
  size_t lines = 0;
  // The main loop's turn: take what the ring holds, one reply per completed line.
  auto take = [&]() {
    bool lost;
    int16_t b;
    while ((b = ring.take(&lost)) >= 0) {
      if (!line.feed((uint8_t)b, lost)) continue;
      if (rig.pending) rig.frames(50);  // let a waiting line through
      if (rig.pending) {
        rig.realtime('^');
        rig.frames(1);
      }
      rig.send(std::string(line.buf, line.len), line.err);
      lines++;
      line.init();
    }
  };
  for (size_t i = 0; i < size; i++) {
    uint8_t b = data[i];
    if (b == 0xFF) {  // a servo frame passes
      rig.frames(1);
      continue;
    }
    if (b == 0xFE) {  // the main loop runs; until then bytes pile up in the ring (and overflow it)
      take();
      continue;
    }
    uint8_t rt = filter.feed(b);
    if (rt) {
      rig.realtime((char)rt);
      continue;
    }
    ring.receive(b, false);
  }
  take();
  rig.frames(10);
  size_t replies = 0;
  for (auto &l : rig.take_output()) {
    if (l.rfind("ok", 0) == 0 || l.rfind("error:", 0) == 0) replies++;
  }
  size_t waiting = rig.pending ? 1 : 0;
  if (replies + waiting != lines) abort();
  for (int j = 0; j < ARM3R_JOINTS; j++) {
    const JointCal &c = rig.settings.joint[j];
    int32_t a = rig.motion.commanded()[j];
    // The start pose is inside the default limits, so the command must stay inside the limits.
    if (a < c.min || a > c.max) abort();
  }
  return 0;
}
