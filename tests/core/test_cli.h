// Runs the built `lipcart` tool (LIPCART_LIPCART_CLI, set by CMake) for CLI tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace lipcart::testing {

struct CliResult {
  int status;          // exit status, -1 if killed by a signal
  std::string output;  // stdout and stderr
};

inline CliResult Lipcart(const std::string& args) {
  const std::string cmd = std::string(LIPCART_LIPCART_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int raw = pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

}  // namespace lipcart::testing
