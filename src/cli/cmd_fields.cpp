// glparity fields: the scene format's state fields, from the one table that the reader,
// the writer and the documentation share (core/scene_fields.hpp).
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/cli.hpp"
#include "core/errors.hpp"
#include "core/scene_fields.hpp"

namespace glp::cli {
namespace {

struct FieldsArgs {
  bool json = false;
  std::string out;
  std::string update_docs;
};

std::string readTextFile(const std::string& path, const std::string& option) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot read the file of " + option + ": " + std::strerror(errno));
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The tables of docs/scene-format.md that the field table generates, each under the
/// heading of its section.
std::string markdown() {
  struct Section {
    const char* title;
    FieldGroup group;
  };
  const Section sections[] = {{"Top level (the state switches)", FieldGroup::TopLevel},
                              {"Lights", FieldGroup::Light},
                              {"Materials", FieldGroup::Material},
                              {"Light model", FieldGroup::LightModel},
                              {"Colour material", FieldGroup::ColorMaterial}};
  std::string out;
  for (const Section& s : sections) out += std::string("### ") + s.title + "\n\n" + fieldsMarkdown(s.group) + "\n";
  return out;
}

GLP_REGISTER_COMMAND("fields", 45, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<FieldsArgs>();
  CLI::App* sub = app.add_subcommand(
      "fields", "Print the scene format's state fields (pointer, GL call, default, valid values) as Markdown or JSON");
  sub->add_flag("--json", a->json, "One JSON object per field (what a front end builds its controls from)");
  sub->add_option("-o,--out", a->out, "Write to this file instead of printing");
  sub->add_option("--update-docs", a->update_docs,
                  "Rewrite the generated tables of this Markdown file (docs/scene-format.md) from the table");
  return [a] {
    if (!a->update_docs.empty()) {
      const std::string doc = readTextFile(a->update_docs, "--update-docs");
      const std::string updated = doing("updating the field tables of " + quotedPath(a->update_docs),
                                        [&] { return withFieldTables(doc); });
      if (updated != doc) writeFileAtomic(a->update_docs, updated);
      std::cout << a->update_docs << (updated == doc ? ": up to date\n" : ": tables rewritten\n");
      return kExitPass;
    }
    if (!a->out.empty()) checkOutputFile(a->out, "--out");
    const std::string text = a->json ? fieldsJson().dump(2) + "\n" : markdown();
    if (a->out.empty()) std::cout << text;
    else writeFileAtomic(a->out, text);
    return kExitPass;
  };
});

}  // namespace
}  // namespace glp::cli
