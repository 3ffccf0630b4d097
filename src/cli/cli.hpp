// The command-line tool's shared parts. Each subcommand lives in its own
// src/cli/cmd_<name>.cpp and registers itself with GLP_REGISTER_COMMAND; main.cpp
// parses, runs the chosen command and maps exceptions to exit codes:
//   0 pass, 1 parity failure, 2 bad input or usage, 3 a requested evaluator unavailable,
//   4 internal error (any other exception: a bug of glparity, reported with what was being done).
// Only this directory prints or chooses exit codes.
#pragma once
#include <functional>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/errors.hpp"

#include "core/backend.hpp"
#include "core/scene.hpp"
#include "gl/selection.hpp"

namespace glp::cli {

enum ExitCode : int { kExitPass = 0, kExitFail = 1, kExitBadInput = 2, kExitUnavailable = 3, kExitInternal = 4 };

/// An exception none of the documented outcomes covers (a bug), with what the command
/// was doing when it came ("reading the scene file X", "writing Y"). Exit code 4.
struct InternalError : std::runtime_error {
  std::string doing;
  InternalError(std::string doing_, const std::string& what) : std::runtime_error(what), doing(std::move(doing_)) {}
};

/// Runs `f`; an exception from it that is none of the documented outcomes (InputError,
/// BackendUnavailable, BackendError, bad_alloc) becomes an InternalError naming `doing`,
/// so that an exit 4 says what failed. The innermost `doing` wins.
template <class F>
decltype(auto) doing(const std::string& what, F&& f) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const BackendUnavailable&) {
    throw;
  } catch (const BackendError&) {
    throw;
  } catch (const InternalError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InternalError(what, e.what());
  }
}

/// `path` as one word for a message (quoted when it holds spaces or other special characters).
std::string quotedPath(const std::string& path);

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

/// scenes/default.json in the data directory (core/data_dir.hpp: $GLP_DATA_DIR, the
/// installed share/glparity, the source tree), or ./scenes/default.json when there is
/// none. Throws InputError naming the path when it is missing.
std::string defaultScenePath();

/// Loads every scene file (variants expanded), in order. Throws InputError.
std::vector<Scene> loadScenes(const std::vector<std::string>& paths);


/// The whole file; InputError naming the path, `what` it was meant to be and why it cannot
/// be read ("no such file", "is a folder", "permission denied", ...).
std::string readTextFile(const std::string& path, const std::string& what);

/// Writes `content` to `path` atomically (temporary file in the same directory,
/// then rename); creates parent directories. Throws InputError naming the path.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Refuses (InputError naming the path and `option`) an output file that cannot be made
/// where asked: a folder on its way that exists is a regular file, or the path itself is
/// a folder. Creates nothing: a command checks its outputs so before it runs, and a bad
/// output path writes nothing (not even the outputs written before it).
void checkOutputFile(const std::string& path, const std::string& option);
/// Same for an output folder: the path and the folders on its way, where they exist, are folders.
void checkOutputDir(const std::string& path, const std::string& option);

/// Whether to draw a progress line: it goes to stderr (\r and an erase-line sequence),
/// so only when stderr is a terminal, whatever stdout is (`run > file` still shows it,
/// `run 2> log` writes no control characters into the log).
bool progressToTerminal();

/// --color: "always" yes, "never" no, "auto" when stdout is a terminal, NO_COLOR is unset
/// or empty (no-color.org) and TERM is not "dumb".
bool useColor(const std::string& mode);

/// Splits "a,b,c" (empty items dropped).
std::vector<std::string> splitList(const std::string& s);

/// The help of --implementation NAME=KIND:PATH (run, sweep, explain, backends; docs/implementations.md).
inline constexpr const char* kImplementationHelp =
    "Also check another GL implementation given by path, NAME=KIND:PATH (repeatable): KIND osmesa (a libOSMesa), "
    "egl (a libEGL) or egl-vendor (a glvnd EGL vendor JSON file); adds the evaluators <id>@NAME, loaded in their "
    "own child processes (docs/implementations.md)";

/// The evaluators of `sel` the user named that cannot run here, as (id, reason): exit code
/// 3 after the command's output. A user's GLSL that does not compile is bad input: throws
/// InputError before anything is written.
std::vector<std::pair<std::string, std::string>> requestedUnavailable(const EvaluatorSelection& sel,
                                                                      double timeout_s = 60);

}  // namespace glp::cli
