// The command-line tool's shared parts. Each subcommand lives in its own
// src/cli/cmd_<name>.cpp and registers itself with GLP_REGISTER_COMMAND; main.cpp
// parses, runs the chosen command and maps exceptions to exit codes:
//   0 pass, 1 parity failure, 2 bad input or usage, 3 a requested evaluator unavailable.
// Only this directory prints or chooses exit codes.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "backend.hpp"
#include "scene.hpp"
#include "selection.hpp"

namespace glp::cli {

enum ExitCode : int { kExitPass = 0, kExitFail = 1, kExitBadInput = 2, kExitUnavailable = 3 };

/// A registered subcommand: `add` creates it on `app` and returns the action to run
/// when it was chosen (the action returns the exit code; it may throw InputError,
/// BackendUnavailable, which main maps to 2 and 3).
struct Command {
  std::string name;
  int order = 100;  // position in --help
  std::function<std::function<int()>(CLI::App& app)> add;
};
std::vector<Command>& commandRegistry();
struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { commandRegistry().push_back(std::move(c)); }
};
#define GLP_CLI_CONCAT2(a, b) a##b
#define GLP_CLI_CONCAT(a, b) GLP_CLI_CONCAT2(a, b)
/// GLP_REGISTER_COMMAND("run", 10, [](CLI::App& app) { ...; return [=]{ ...; return 0; }; });
#define GLP_REGISTER_COMMAND(name, order, ...)                                    \
  static ::glp::cli::CommandRegistrar GLP_CLI_CONCAT(glp_cmd_, __LINE__)( \
      ::glp::cli::Command{name, order, __VA_ARGS__})

/// scenes/default.json: next to the executable's source tree (GLP_SOURCE_DIR), or
/// ./scenes/default.json. Throws InputError when neither exists.
std::string defaultScenePath();

/// Loads every scene file (variants expanded), in order. Throws InputError.
std::vector<Scene> loadScenes(const std::vector<std::string>& paths);


/// Writes `content` to `path` atomically (temporary file in the same directory,
/// then rename); creates parent directories. Throws InputError naming the path.
void writeFileAtomic(const std::string& path, const std::string& content);

/// True when stdout is a terminal (progress lines).
bool stdoutIsTerminal();

/// Splits "a,b,c" (empty items dropped).
std::vector<std::string> splitList(const std::string& s);

/// Refuses (InputError) to run when an explicitly requested evaluator cannot run here,
/// after printing nothing: returns the list of (id, reason) that are unavailable.
std::vector<std::pair<std::string, std::string>> unavailable(const BackendSelection& sel);

}  // namespace glp::cli
