// glparity: checks OpenGL fixed-function lighting against a double reference,
// term by term. This file parses the command line, runs the chosen subcommand
// (src/cli/cmd_*.cpp) and maps errors to the documented exit codes:
//   0 pass · 1 parity failure · 2 bad input or usage · 3 requested evaluator unavailable ·
//   4 internal error (a bug of glparity: the message names the command and what it was doing).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "cli/cli.hpp"
#include "cli/text_wrap.hpp"
#include "core/errors.hpp"
#include "gl/common_worker.hpp"
#include "core/provenance.hpp"
#include "core/scene_json.hpp"

namespace {

/// " (did you mean 'x'?)" for the known name nearest to `name`, or "".
std::string didYouMean(const std::string& name, const std::vector<std::string>& known) {
  const std::vector<std::string_view> views(known.begin(), known.end());
  const std::string near = glp::scene_detail::nearestName(name, views);
  return near.empty() ? "" : " (did you mean '" + near + "'?)";
}

/// The first word that is not a command, as a usage error naming the nearest one; "" when
/// the first word is an option or a command.
std::string unknownCommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  const std::string word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == word) return "";
    names.push_back(sub->get_name());
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return "unknown command '" + word + "'" + didYouMean(word, names) + "; the commands are " + list;
}

/// For an argument `sub` does not know: the nearest of its options, as a usage error.
std::string unknownOption(const CLI::App& sub, int argc, char** argv) {
  std::vector<std::string> names;
  for (const CLI::Option* o : sub.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  bool in_sub = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (!in_sub) {
      in_sub = a == sub.get_name();
      continue;
    }
    if (a == "--") break;
    if (a.size() < 2 || a[0] != '-') continue;
    if (a.rfind("--", 0) == 0) a = a.substr(0, a.find('='));
    else a = a.substr(0, 2);
    if (std::find(names.begin(), names.end(), a) != names.end()) continue;
    return "glparity " + sub.get_name() + ": unknown option '" + a + "'" + didYouMean(a, names) +
           " (see glparity " + sub.get_name() + " --help)";
  }
  return "";
}

/// CLI11's help, wrapped to the terminal (text_wrap.hpp).
class WrappingFormatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    return glp::cli::wrapText(CLI::Formatter::make_help(app, std::move(name), mode), glp::cli::terminalWidth());
  }
};

/// The commands, one a line with what each does, for a bare `glparity`.
std::string commandList(const CLI::App& app) {
  std::string out = "glparity: a command is required. The commands:\n";
  size_t w = 0;
  const auto subs = app.get_subcommands([](const CLI::App*) { return true; });
  for (const CLI::App* sub : subs) w = std::max(w, sub->get_name().size());
  for (const CLI::App* sub : subs)
    out += "  " + sub->get_name() + std::string(w + 2 - sub->get_name().size(), ' ') + sub->get_description() + "\n";
  out += "Run glparity COMMAND --help for a command's options, glparity --help for the exit codes.\n";
  return glp::cli::wrapText(out, glp::cli::terminalWidth());
}

/// "glparity: error: MESSAGE", formatted for a terminal (text_wrap.hpp) when stderr is one.
std::string errorText(const std::string& message) {
  const std::string text = "glparity: error: " + message;
  return glp::cli::wrapMessages(2) ? glp::cli::formatMessage(text, glp::cli::terminalWidth(2)) : text;
}

/// Every command waits for the GL worker processes it started before it exits.
struct ReapWorkersAtExit {
  ~ReapWorkersAtExit() { glp::gl::stopWorkers(); }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace glp;
  using namespace glp::cli;
  CLI::App app{"glparity: OpenGL fixed-function lighting, checked pixel by pixel and term by term\n"
               "against a double-precision reference of GL 2.1 section 2.14.1.\n"
               "Exit codes: 0 pass, 1 parity failure, 2 bad input or usage, 3 a requested evaluator unavailable,\n"
               "4 internal error (a bug: please report it)."};
  app.formatter(std::make_shared<WrappingFormatter>());
  app.require_subcommand(1);
  app.set_version_flag("--version", "glparity " + toolVersion());
  setCommandLine(argc, argv);
  auto& registry = commandRegistry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const Command& a, const Command& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  for (auto& c : registry) {
    const size_t n0 = app.get_subcommands([](CLI::App*) { return true; }).size();
    std::function<int()> action = c.add(app);
    auto subs = app.get_subcommands([](CLI::App*) { return true; });
    CLI::App* sub = subs.size() > n0 ? subs.back() : nullptr;
    actions.emplace_back(sub, std::move(action));
  }
  if (const std::string e = unknownCommand(app, argc, argv); !e.empty()) {
    std::cerr << errorText(e) << "\n";
    return kExitBadInput;
  }
  if (argc < 2) {
    std::cerr << commandList(app);
    return kExitBadInput;
  }
  const ReapWorkersAtExit reap_workers;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    for (auto& [sub, action] : actions)
      if (sub && sub->parsed())
        if (const std::string m = unknownOption(*sub, argc, argv); !m.empty()) {
          std::cerr << "glparity: error: " << m << "\n";
          return kExitBadInput;
        }
    app.exit(e);
    return kExitBadInput;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  std::string command = "glparity";  // for the message of an internal error
  try {
    for (auto& [sub, action] : actions)
      if (sub && sub->parsed()) {
        command = "glparity " + sub->get_name();
        return action();
      }
    std::cerr << "glparity: no command given (see --help)\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cout.flush();
    std::cerr << errorText(e.what()) << "\n";
    return kExitBadInput;
  } catch (const BackendUnavailable& e) {
    std::cout.flush();
    std::cerr << "glparity: evaluator unavailable: " << e.what() << "\n";
    return kExitUnavailable;
  } catch (const BackendError& e) {
    std::cout.flush();
    std::cerr << "glparity: evaluator failed: " << e.what() << "\n";
    return kExitFail;
  } catch (const std::bad_alloc&) {
    std::cerr << "glparity: error: out of memory\n";
    return kExitBadInput;
  } catch (const InternalError& e) {
    // Not a documented outcome: a bug of glparity. Reported with what was being done, never a crash.
    std::cout.flush();
    std::cerr << "glparity: internal error in '" << command << "' while " << e.doing << ": " << e.what()
              << " (a bug: please report it)\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << "glparity: internal error in '" << command << "': " << e.what()
              << " (a bug: please report it)\n";
    return kExitInternal;
  } catch (...) {
    std::cout.flush();
    std::cerr << "glparity: internal error in '" << command << "': an exception of unknown type"
              << " (a bug: please report it)\n";
    return kExitInternal;
  }
}
