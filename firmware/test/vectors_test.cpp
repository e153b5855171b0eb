// The shared vectors (test/vectors.txt), C++ side: CRCs, line parsing, and whole sessions with the
// protocol layer whose output must match byte for byte. The TypeScript tests read the same file.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "calibration.h"
#include "crc16.h"
#include "session.h"

static std::string at(const Vector &v) { return "vectors.txt line " + std::to_string(v.line); }

TEST(Vectors, FileHasEveryKind) {
  auto vs = read_vectors();
  int crc = 0, parse = 0, sessions = 0, outputs = 0;
  for (auto &v : vs) {
    crc += v.kind == "crc";
    parse += v.kind == "parse" || v.kind == "encode";
    sessions += v.kind == "session";
    outputs += v.kind == "<";
  }
  EXPECT_GE(crc, 3);
  EXPECT_GE(parse, 40);
  EXPECT_GE(sessions, 5);
  EXPECT_GE(outputs, 80);
}

TEST(Vectors, Crc) {
  for (auto &v : read_vectors()) {
    if (v.kind != "crc") continue;
    ASSERT_EQ(v.fields.size(), 2u) << at(v);
    char hex[5];
    snprintf(hex, sizeof hex, "%04X", crc16(v.fields[0].data(), v.fields[0].size()));
    EXPECT_EQ(hex, v.fields[1]) << at(v);
  }
}

TEST(Vectors, Parse) {
  for (auto &v : read_vectors()) {
    if (v.kind != "parse" && v.kind != "encode") continue;
    ASSERT_EQ(v.fields.size(), 2u) << at(v);
    EXPECT_EQ(canonical_parse(v.fields[0]), v.fields[1]) << at(v) << ": " << v.fields[0];
  }
}

TEST(Vectors, Sessions) {
  auto vs = read_vectors();
  int ran = 0;
  for (size_t i = 0; i < vs.size(); i++) {
    if (vs[i].kind != "session") continue;
    std::string name = vs[i].fields.at(0);
    Rig rig;
    rig.boot();
    std::vector<std::string> out;
    size_t next = 0;
    auto pull = [&]() {
      for (auto &l : rig.take_output()) out.push_back(l);
    };
    for (i++; i < vs.size() && vs[i].kind != "end"; i++) {
      const Vector &v = vs[i];
      const std::string &k = v.kind;
      if (k == ">") {
        rig.send(v.fields.at(0));
      } else if (k == "bad") {
        rig.send(v.fields.at(1), (uint8_t)std::stoi(v.fields.at(0)));
      } else if (k == "wire") {
        rig.wire(v.fields.at(0));
      } else if (k == "rt") {
        // A printable byte as itself, a control byte as 0xHH (the cancel byte, 0x18).
        const std::string &f = v.fields.at(0);
        rig.realtime(f.size() == 4 && f.compare(0, 2, "0x") == 0 ? (char)std::stoi(f.substr(2), nullptr, 16) : f.at(0));
      } else if (k == "frames") {
        rig.frames(std::stoi(v.fields.at(0)));
      } else if (k == "measured") {
        std::istringstream in(v.fields.at(0));
        for (int j = 0; j < ARM3R_JOINTS; j++) in >> rig.hal.meas[j];
      } else if (k == "<") {
        pull();
        ASSERT_LT(next, out.size()) << "session '" << name << "', " << at(v) << ": expected " << v.fields.at(0)
                                    << " but the firmware wrote nothing more";
        EXPECT_EQ(out[next], v.fields.at(0)) << "session '" << name << "', " << at(v);
        next++;
        continue;
      } else {
        FAIL() << at(v) << ": unknown record '" << k << "' in a session";
      }
      // After each input, everything the firmware wrote must be accounted for by the next '<' lines.
    }
    pull();
    EXPECT_EQ(next, out.size()) << "session '" << name << "': the firmware wrote more: "
                                << (next < out.size() ? out[next] : "");
    EXPECT_FALSE(rig.pending) << "session '" << name << "' ended with a line still waiting";
    ran++;
  }
  EXPECT_GE(ran, 5);
}

static JointCal cal_from(const std::string &spec) {
  // "offset dir uspd center c1,...,c7" or "offset dir lo hi"
  Settings s;
  settings_defaults(&s);
  JointCal c = s.joint[0];
  std::istringstream in(spec);
  int offset, dir;
  in >> offset >> dir;
  c.offset = (int16_t)offset;
  c.dir = (int8_t)dir;
  std::string rest;
  std::getline(in, rest);
  std::istringstream r(rest);
  int a, b;
  r >> a >> b;
  std::string table;
  if (r >> table) {
    c.uspd = (uint16_t)a;
    c.center = (uint16_t)b;
    std::replace(table.begin(), table.end(), ',', ' ');
    std::istringstream t(table);
    for (int k = 0; k < CAL_TABLE; k++) {
      int v;
      t >> v;
      c.corr[k] = (int16_t)v;
    }
  } else {
    c.fb_lo = (uint16_t)a;
    c.fb_hi = (uint16_t)b;
  }
  return c;
}

TEST(Vectors, CalibrationMaths) {
  int n = 0;
  for (auto &v : read_vectors()) {
    if (v.kind == "pulse") {
      JointCal c = cal_from(v.fields.at(0));
      EXPECT_EQ(cal_ticks(&c, std::stoi(v.fields.at(1))), std::stoi(v.fields.at(2))) << at(v);
      n++;
    } else if (v.kind == "feedback") {
      JointCal c = cal_from(v.fields.at(0));
      EXPECT_EQ(cal_feedback_angle(&c, std::stoi(v.fields.at(1))), std::stoi(v.fields.at(2))) << at(v);
      n++;
    }
  }
  EXPECT_GE(n, 100);
}
