#include "session.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "command.h"
#include "frame.h"
#include "lineio.h"

#ifndef ARM3R_VECTORS
#define ARM3R_VECTORS "test/vectors.txt"
#endif

std::vector<Vector> read_vectors() {
  std::ifstream in(ARM3R_VECTORS);
  if (!in) throw std::runtime_error("cannot open " ARM3R_VECTORS);
  std::vector<Vector> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    n++;
    if (line.empty() || line[0] == '#') continue;
    Vector v;
    v.line = n;
    size_t start = 0;
    bool first = true;
    for (;;) {
      size_t tab = line.find('\t', start);
      std::string f = line.substr(start, tab == std::string::npos ? std::string::npos : tab - start);
      if (first) v.kind = f;
      else v.fields.push_back(f);
      first = false;
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    out.push_back(v);
  }
  return out;
}

std::string canonical_parse(const std::string &raw) {
  Frame f;
  uint8_t e = frame_parse(raw.data(), (uint8_t)raw.size(), &f);
  if (e) return "error=" + std::to_string(e);
  Command c;
  e = command_parse(f.body, f.body_len, &c);
  if (e) return "error=" + std::to_string(e);
  std::string s = "n=" + (f.numbered ? std::to_string(f.n) : std::string("-")) + " " + command_word(c.op);
  for (int i = 0; i < c.nargs; i++) s += " " + std::to_string(c.arg[i]);
  return s;
}

static std::string *g_out;
static void sink(uint8_t b) { g_out->push_back((char)b); }
static std::string out_buffer;

Rig::Rig() : writer(sink), protocol(motion, settings, hal, writer) {
  g_out = &out_buffer;
  out_buffer.clear();
  settings_defaults(&settings);
  int32_t pose[ARM3R_JOINTS];
  hal.measured(pose);
  motion.init(pose);
  protocol.init();
  filter.init();
  ring.init();
  assembler.init();
}

void Rig::boot() {
  report_banner(writer);
  report_msg(writer, MSG_SETTINGS_DEFAULTS);
}

void Rig::try_pending() {
  if (!pending) return;
  if (protocol.line(pending_line.data(), (uint8_t)pending_line.size(), pending_err, pending_before_cancel) ==
      LINE_DONE) {
    pending = false;
    pending_before_cancel = false;
  }
}

void Rig::send(const std::string &line, uint8_t rx_err) {
  if (pending) throw std::logic_error("a line is still waiting for a queue slot");
  protocol.tick(now, true);
  pending = true;
  pending_line = line;
  pending_err = rx_err;
  try_pending();
}

void Rig::realtime(char b) {
  protocol.tick(now, true);
  if ((uint8_t)b == RT_CANCEL && pending) pending_before_cancel = true;  // as app.cpp does
  protocol.realtime((uint8_t)b);
  try_pending();  // the main loop takes the waiting line again in the same pass
}

static std::string unescape(const std::string &s) {
  std::string out;
  for (size_t i = 0; i < s.size(); i++) {
    if (s[i] != '\\' || i + 1 == s.size()) {
      out += s[i];
      continue;
    }
    char e = s[++i];
    if (e == 'n') out += '\n';
    else if (e == 'r') out += '\r';
    else if (e == 'x' && i + 2 < s.size()) {
      out += (char)std::stoi(s.substr(i + 1, 2), nullptr, 16);
      i += 2;
    } else out += e;
  }
  return out;
}

void Rig::wire(const std::string &escaped) {
  for (char ch : unescape(escaped)) {
    uint8_t rt = filter.feed((uint8_t)ch);
    if (rt) realtime((char)rt);
    else ring.receive((uint8_t)ch, false);
  }
  bool lost;
  int16_t b;
  while ((b = ring.take(&lost)) >= 0) {
    if (assembler.feed((uint8_t)b, lost)) {
      send(std::string(assembler.buf, assembler.len), assembler.err);
      assembler.init();
    }
  }
}

void Rig::frames(int n) {
  for (int i = 0; i < n; i++) {
    now += ARM3R_FRAME_MS;
    motion.frame(ARM3R_FRAME_MS, settings);
    protocol.tick(now, false);
    try_pending();
  }
}

std::vector<std::string> Rig::take_output() {
  std::vector<std::string> lines;
  size_t start = 0, nl;
  while ((nl = out_buffer.find('\n', start)) != std::string::npos) {
    lines.push_back(out_buffer.substr(start, nl - start));
    start = nl + 1;
  }
  out_buffer.erase(0, start);
  return lines;
}
