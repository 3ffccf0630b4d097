// The one evaluator grammar (selection.hpp selectEvaluators): ids and globs, EGL devices,
// a user's GLSL.
#include "gl/selection.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "gl/backend_fixed.hpp"
#include "gl/backend_user_glsl.hpp"
#include "gl/backend_user_gles2.hpp"
#include "gl/implementations.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"

namespace glp {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    if (a != std::string::npos) v.push_back(item.substr(a, b - a + 1));
  }
  return v;
}

}  // namespace

EvaluatorSelection selectEvaluators(const std::string& spec, const std::vector<std::string>& user_glsl,
                                    const std::string& default_spec, const std::vector<std::string>& implementations,
                                    const std::vector<std::string>& user_gles2) {
  EvaluatorSelection sel;
  gl::ImplementationEvaluators impls(implementations);
  std::map<std::string, std::unique_ptr<Backend>> users;  // by id
  std::vector<std::string> user_order;
  for (const std::string& arg : user_glsl) {
    const size_t eq = arg.find('=');
    const std::string path = eq == std::string::npos ? arg : arg.substr(eq + 1);
    const std::string name =
        fmt::nameComponent(eq == std::string::npos ? std::filesystem::path(path).stem().string() : arg.substr(0, eq));
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path, "", "cannot read the user GLSL file (--user-glsl)");
    std::ostringstream text;
    text << f.rdbuf();
    auto b = std::make_unique<UserGlslBackend>(name, path, text.str());
    const std::string id = b->id();
    if (users.count(id)) throw InputError("--user-glsl", arg, "the name \"" + name + "\" is given twice (use NAME=FILE)");
    users.emplace(id, std::move(b));
    user_order.push_back(id);
  }
  for (const std::string& arg : user_gles2) {
    std::unique_ptr<Backend> b = makeUserGles2Backend(arg);
    const std::string id = b->id();
    if (users.count(id)) throw InputError("--user-gles2", arg, "the name of " + id + " is given twice (use NAME=FILE)");
    users.emplace(id, std::move(b));
    user_order.push_back(id);
  }
  auto push = [&](std::unique_ptr<Backend> b, bool requested) {
    for (const auto& have : sel.backends)
      if (have->id() == b->id()) return;
    sel.backends.push_back(std::move(b));
    sel.requested.push_back(requested);
  };
  const bool explicit_spec = !split(spec).empty();
  const std::string effective = explicit_spec ? spec : (users.empty() ? default_spec : "");
  for (const std::string& item : split(effective)) {
    if (gl::ImplementationEvaluators::names(item)) {
      for (auto& b : impls.take(item)) push(std::move(b), true);
      continue;
    }
    const EvaluatorItem what = parseEvaluatorItem(item);
    if (what.kind == EvaluatorItem::Kind::UserGlsl || what.kind == EvaluatorItem::Kind::UserGles2) {
      auto it = users.find(item);
      if (it == users.end())
        throw InputError("--backends", item,
                         std::string(what.kind == EvaluatorItem::Kind::UserGlsl ? "no --user-glsl" : "no --user-gles2") +
                             " file is named \"" + what.name + "\"");
      push(std::move(it->second), true);
      users.erase(it);
      continue;
    }
    if (what.kind == EvaluatorItem::Kind::EglDevice) {
      push(std::make_unique<FixedFunctionBackend>(FixedFunctionBackend::Platform::Egl, "", what.name), explicit_spec);
      continue;
    }
    BackendSelection one = selectBackends(item);
    for (auto& b : one.backends) push(std::move(b), explicit_spec);
  }
  for (const std::string& id : user_order)
    if (users.count(id)) push(std::move(users[id]), true);
  for (auto& b : impls.unnamed()) push(std::move(b), true);
  return sel;
}

}  // namespace glp
