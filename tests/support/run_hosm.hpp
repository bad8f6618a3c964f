#pragma once
// Runs the hosm binary (HOSM_BINARY) with arguments and captures its exit code, stdout and
// stderr, for the tests of the program's command-line contract.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace hosm::testing {

struct RunResult {
  int code = -1;
  std::string out, err;
};

inline RunResult run_hosm(const std::string& args) {
  // One stderr file per call and process: ctest runs several of these tests at once.
  static int calls = 0;
  const std::string errfile =
      ::testing::TempDir() + "hosm_err_" + std::to_string(::getpid()) + "_" + std::to_string(++calls) + ".txt";
  const std::string cmd = std::string(HOSM_BINARY) + " " + args + " 2>" + errfile;
  RunResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(errfile);
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  std::remove(errfile.c_str());
  return r;
}

}  // namespace hosm::testing
