// glparity list [GLOB...]: the case tree that `glparity sweep` runs.
#include <fnmatch.h>

#include <cstdio>
#include <iostream>
#include <map>

#include "tools/sweep/cases.hpp"
#include "cli/cli.hpp"
#include "core/errors.hpp"

namespace glp::cli {
namespace {

struct ListArgs {
  std::vector<std::string> globs;  // each may be a comma list, as sweep --include
  bool tree = false;
  size_t random = 0;
  uint64_t seed = 1;
  std::vector<std::string> corpus;
  bool no_corpus = false, no_families = false;
};

/// A node of the dotted-name tree and how many cases lie below it.
struct Node {
  std::map<std::string, Node> children;
  size_t cases = 0;
  bool leaf = false;
};

void printTree(const Node& n, int depth, std::string& out) {
  for (const auto& [name, child] : n.children) {
    out += std::string(size_t(depth) * 2, ' ') + name;
    if (!child.children.empty()) out += " (" + std::to_string(child.cases) + ")";
    out += "\n";
    printTree(child, depth + 1, out);
  }
}

int listCommand(const ListArgs& a) {
  cases::CatalogueOptions o;
  o.corpus_dirs = a.corpus;
  o.corpus = !a.no_corpus;
  o.families = !a.no_families;
  o.random = a.random;
  o.seed = a.seed;
  std::vector<cases::Case> all = doing("reading the case catalogue", [&] { return cases::buildCatalogue(o); });
  std::vector<std::string> globs;
  for (const std::string& g : a.globs)
    for (const std::string& one : splitList(g)) globs.push_back(one);
  auto matches = [](const std::string& glob, const std::string& name) { return fnmatch(glob.c_str(), name.c_str(), 0) == 0; };
  // A glob that selects nothing is a mistake, named on its own (as sweep --include does).
  for (const std::string& g : globs) {
    bool any = false;
    for (const cases::Case& c : all) any = any || matches(g, c.name);
    if (!any) throw InputError("glparity list", g, "matches no case (see glparity list --tree for the names)");
  }
  std::vector<std::string> names;
  for (const cases::Case& c : all) {
    bool in = globs.empty();
    for (const std::string& g : globs) in = in || matches(g, c.name);
    if (in) names.push_back(c.name);
  }
  if (names.empty()) throw InputError("glparity list", "", "the catalogue holds no case");
  if (!a.tree) {
    std::string out;
    for (const std::string& n : names) out += n + "\n";
    std::cout << out;
    return kExitPass;
  }
  Node root;
  // Tree order is the catalogue's (corpus, lighting, pairwise, random); a map sorts
  // siblings by name, which keeps families together.
  for (const std::string& n : names) {
    Node* node = &root;
    ++root.cases;
    size_t start = 0;
    for (;;) {
      const size_t dot = n.find('.', start);
      node = &node->children[n.substr(start, dot == std::string::npos ? std::string::npos : dot - start)];
      ++node->cases;
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    node->leaf = true;
  }
  std::string out = std::to_string(root.cases) + " cases\n";
  printTree(root, 0, out);
  std::cout << out;
  return kExitPass;
}

GLP_REGISTER_COMMAND("list", 50, [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<ListArgs>();
  CLI::App* sub = app.add_subcommand("list", "Print the case tree of `glparity sweep` (corpus, lighting, pairwise, random)");
  sub->add_option("globs", a->globs,
                  "Only names matching one of these globs (several, or comma-separated as sweep --include; e.g. "
                  "'lighting.spot.*,pairwise.*')");
  sub->add_flag("--tree", a->tree, "Indented tree with the number of cases under each node");
  sub->add_option("--random", a->random, "Also list N random states")->capture_default_str();
  sub->add_option("--seed", a->seed, "Seed of the random states")->capture_default_str();
  sub->add_option("--corpus", a->corpus, "Scene corpus directories (default: tests/scenes and scenes of the data directory, docs/run.md)");
  sub->add_flag("--no-corpus", a->no_corpus, "Leave the scene corpus out");
  sub->add_flag("--no-families", a->no_families, "Leave the generated lighting.* and pairwise.* families out");
  return [a] { return listCommand(*a); };
});

}  // namespace
}  // namespace glp::cli
