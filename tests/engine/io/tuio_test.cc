// TUIO 1.1 on the wire: the bytes a UDP listener receives, decoded as OSC.
#include "engine/io/tuio.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace mt {
namespace {

using Arg = std::variant<int32_t, float, std::string>;
struct OscMessage {
  std::string address, types;
  std::vector<Arg> args;
};

uint32_t Be32(const uint8_t* p) { return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3]; }

std::string OscString(const uint8_t* p, size_t* off, size_t end) {
  std::string s(reinterpret_cast<const char*>(p + *off));
  EXPECT_LT(*off + s.size(), end);
  *off += (s.size() + 4) & ~size_t(3);  // NUL-terminated, padded to 4
  return s;
}

// A bundle: "#bundle", a time tag, then (size, message) elements.
std::vector<OscMessage> ParseBundle(const std::vector<uint8_t>& b, uint64_t* timetag) {
  std::vector<OscMessage> out;
  EXPECT_GE(b.size(), 16u);
  EXPECT_EQ(std::memcmp(b.data(), "#bundle\0", 8), 0);
  *timetag = (uint64_t(Be32(&b[8])) << 32) | Be32(&b[12]);
  size_t off = 16;
  while (off + 4 <= b.size()) {
    const uint32_t size = Be32(&b[off]);
    off += 4;
    const size_t end = off + size;
    EXPECT_LE(end, b.size());
    EXPECT_EQ(size % 4, 0u);
    OscMessage m;
    size_t p = off;
    m.address = OscString(b.data(), &p, end);
    m.types = OscString(b.data(), &p, end);
    EXPECT_EQ(m.types[0], ',');
    for (char t : m.types.substr(1)) {
      if (t == 'i') m.args.emplace_back(static_cast<int32_t>(Be32(&b[p]))), p += 4;
      else if (t == 'f') {
        uint32_t u = Be32(&b[p]);
        float f;
        std::memcpy(&f, &u, 4);
        m.args.emplace_back(f), p += 4;
      } else if (t == 's') m.args.emplace_back(OscString(b.data(), &p, end));
      else ADD_FAILURE() << "unexpected type " << t;
    }
    EXPECT_EQ(p, end) << m.address;
    out.push_back(m);
    off = end;
  }
  return out;
}

TEST(TuioSender, TwoBundlesOfTuio11PerFrame) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  timeval tv{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const int port = ntohs(addr.sin_port);

  DisplayGeometry d{500, 300};
  TuioSender tuio("127.0.0.1:" + std::to_string(port), d, 60);
  // A touch at (125, 75) mm moving right, and a hover 30 mm up.
  ASSERT_TRUE(tuio.Send(7, {{3, 125, 75, 0.5, 50, 0, 0, 10}, {5, 400, 225, 30, 0, -30, 6, 0}}));

  for (int profile = 0; profile < 2; ++profile) {
    std::vector<uint8_t> buf(65536);
    const ssize_t n = recv(fd, buf.data(), buf.size(), 0);
    ASSERT_GT(n, 0);
    buf.resize(static_cast<size_t>(n));
    uint64_t tt = 0;
    const auto msgs = ParseBundle(buf, &tt);
    EXPECT_EQ(tt, 1u);  // "immediately"
    const std::string path = profile == 0 ? "/tuio/2Dcur" : "/tuio/3Dcur";
    ASSERT_EQ(msgs.size(), 5u);  // source, alive, set, set, fseq
    for (const auto& m : msgs) EXPECT_EQ(m.address, path);
    EXPECT_EQ(msgs[0].types, ",ss");
    EXPECT_EQ(std::get<std::string>(msgs[0].args[0]), "source");
    EXPECT_EQ(std::get<std::string>(msgs[0].args[1]).rfind("mirrortrack@", 0), 0u);
    EXPECT_EQ(msgs[1].types, ",sii");
    EXPECT_EQ(std::get<std::string>(msgs[1].args[0]), "alive");
    EXPECT_EQ(std::get<int32_t>(msgs[1].args[1]), 3);
    EXPECT_EQ(std::get<int32_t>(msgs[1].args[2]), 5);
    const OscMessage& set = msgs[2];
    EXPECT_EQ(set.types, profile == 0 ? ",sifffff" : ",sifffffff");
    EXPECT_EQ(std::get<std::string>(set.args[0]), "set");
    EXPECT_EQ(std::get<int32_t>(set.args[1]), 3);
    EXPECT_FLOAT_EQ(std::get<float>(set.args[2]), 0.25f);  // x / W
    EXPECT_FLOAT_EQ(std::get<float>(set.args[3]), 0.75f);  // TUIO's y runs down from the top
    if (profile == 0) {
      EXPECT_FLOAT_EQ(std::get<float>(set.args[4]), 0.1f);  // X = vx / W per second
      EXPECT_FLOAT_EQ(std::get<float>(set.args[5]), 0.0f);
      EXPECT_FLOAT_EQ(std::get<float>(set.args[6]), 10.0f / 500);  // m
    } else {
      EXPECT_NEAR(std::get<float>(msgs[3].args[4]), 0.5f, 1e-6);   // z = 30 / 60
      EXPECT_NEAR(std::get<float>(msgs[3].args[7]), 0.1f, 1e-6);   // Z = 6 / 60
      EXPECT_NEAR(std::get<float>(msgs[3].args[6]), 0.1f, 1e-6);   // Y = +30 / 300 (y flipped)
    }
    EXPECT_EQ(msgs[4].types, ",si");
    EXPECT_EQ(std::get<std::string>(msgs[4].args[0]), "fseq");
    EXPECT_EQ(std::get<int32_t>(msgs[4].args[1]), 7);
  }
  close(fd);
}

TEST(TuioSender, BadTargetsAreBadInput) {
  EXPECT_EQ(testing::InputErrorOf([] { TuioSender("127.0.0.1:port", {}); }), "--tuio: expected HOST:PORT, got '127.0.0.1:port'");
  EXPECT_EQ(testing::InputErrorOf([] { TuioSender(":3333", {}); }), "--tuio: expected HOST:PORT, got ':3333'");
}

}  // namespace
}  // namespace mt
