// Runs the real executable, as a user or script would.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/session.h"
#include "tests/support/temp_dir.h"

namespace {

struct CmdResult {
  int code = -1;
  std::string out, err;
};

CmdResult Exec(const std::string& args) {
  const std::string err_file = (std::filesystem::temp_directory_path() / "mt_cli_test_err.txt").string();
  const std::string cmd = std::string(MT_EXE) + " " + args + " 2>" + err_file;
  CmdResult r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  FILE* e = fopen(err_file.c_str(), "r");
  while (e && (n = fread(buf.data(), 1, buf.size(), e)) > 0) r.err.append(buf.data(), n);
  if (e) fclose(e);
  return r;
}

std::string LastLine(const std::string& s) {
  std::string t = s;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  return t.substr(t.rfind('\n') == std::string::npos ? 0 : t.rfind('\n') + 1);
}

TEST(Cli, HelpListsSubcommandsAndExitsZero) {
  const CmdResult r = Exec("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("simulate"), std::string::npos);
  const CmdResult s = Exec("simulate --help");
  EXPECT_EQ(s.code, 0);
  EXPECT_NE(s.out.find("--frames"), std::string::npos);
  EXPECT_NE(s.out.find("--seed"), std::string::npos);
}

TEST(Cli, SimulateWritesASessionAndEndsWithJson) {
  const auto dir = mt::testing::TempDir() / "s";
  const CmdResult r = Exec("simulate --out " + dir.string() + " --frames 3 --seed 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(LastLine(r.out));
  EXPECT_EQ(j["command"], "simulate");
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["cameras"], 3);
  EXPECT_EQ(mt::ReadSessionInfo(dir.string()).frames, 3);
  const CmdResult d = Exec("simulate --kind depth --out " + (dir.parent_path() / "d").string() + " --frames 2");
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(mt::ReadSessionInfo((dir.parent_path() / "d").string()).kind, mt::SessionKind::kDepth);
}

TEST(Cli, BadInputExitsTwoWithOneClearLine) {
  const auto dir = mt::testing::TempDir() / "s";
  EXPECT_EQ(Exec("simulate --out " + dir.string() + " --frames 0").code, 2);
  EXPECT_EQ(Exec("simulate --out " + dir.string() + " --kind stereo").code, 2);
  EXPECT_EQ(Exec("simulate").code, 2);  // --out is required
  EXPECT_EQ(Exec("no-such-command").code, 2);
  ASSERT_EQ(Exec("simulate --out " + dir.string() + " --frames 1").code, 0);
  const CmdResult again = Exec("simulate --out " + dir.string() + " --frames 1");
  EXPECT_EQ(again.code, 2);
  EXPECT_EQ(again.err, "mirrortrack: " + dir.string() + ": already holds a session (use --force to overwrite)\n");
}

}  // namespace
