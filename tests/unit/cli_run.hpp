// Running the glparity executable (or any shell command) from a test: one helper for
// every end-to-end test file.
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace glp::test {

struct CliRun {
  int code = -1;    // the exit code; -1 when the shell did not exit normally
  int signal = 0;   // a signal that ended the command (the shell reports it as exit 128 + N)
  std::string out;  // what the command wrote to stdout (and stderr, where redirected there)
};

/// Runs `cmd` through /bin/sh -c and collects its stdout.
inline CliRun runShell(const std::string& cmd) {
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (r.code > 128) r.signal = r.code - 128;
  return r;
}

/// The shell command that runs `glparity ARGS` (the shell sees ARGS), with `env`
/// assignments (or an `env -u NAME` prefix) in front; no redirection.
inline std::string cliCommand(const std::string& args, const std::string& env = "") {
  return env + (env.empty() ? "" : " ") + "'" + std::string(GLP_CLI_PATH) + "' " + args;
}

/// Runs `glparity ARGS` with stdout and stderr together.
inline CliRun glparity(const std::string& args, const std::string& env = "") {
  return runShell(cliCommand(args, env) + " 2>&1");
}

}  // namespace glp::test
