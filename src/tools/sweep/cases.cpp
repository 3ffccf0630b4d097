#include "tools/sweep/cases.hpp"
#include "core/data_dir.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "core/scene_json.hpp"
#include "core/scene_write.hpp"

namespace glp::cases {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string readText(const std::string& path, const std::string& what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot read the " + what);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void addSceneFile(const fs::path& file, const std::string& prefix, bool skip_non_scenes, std::vector<Case>& out,
                  std::set<std::string>& names) {
  const std::string text = readText(file.string(), "scene file");
  if (skip_non_scenes) {
    // Mesh files (scenes/bunny.json) sit beside the scenes: a scene has a "mesh".
    json root;
    try {
      root = json::parse(text);
    } catch (const json::exception& e) {
      throw InputError(file.string(), "", std::string("not valid JSON: ") + e.what());
    }
    if (!root.is_object() || !root.contains("mesh")) return;
  }
  // The one reader, once per file: variants are merged there.
  std::vector<Scene> scenes = parseScene(text, file.string());
  const std::vector<json> meshes = sceneMeshObjects(text, file.string());
  if (meshes.size() != scenes.size()) throw std::logic_error("sceneMeshObjects and parseScene disagree on " + file.string());
  std::string base = prefix + "." + nameComponent(file.stem().string());
  for (int k = 2; names.count(base); ++k) base = prefix + "." + nameComponent(file.stem().string()) + "_" + std::to_string(k);
  for (size_t k = 0; k < scenes.size(); ++k) {
    const std::string variant = variantName(scenes[k]);
    std::string name = variant.empty() ? base : base + "." + nameComponent(variant);
    names.insert(name);
    scenes[k].name = name;
    out.push_back(Case{std::move(name), std::move(scenes[k]), meshes[k], file.string()});
  }
}

std::vector<std::string> defaultCorpusDirs() {
  const fs::path data(dataDir());
  return {(data / "tests" / "scenes").string(), (data / "scenes").string()};
}

bool matchesAny(const std::string& name, const std::vector<std::string>& globs) {
  for (const std::string& g : globs)
    if (fnmatch(g.c_str(), name.c_str(), 0) == 0) return true;
  return false;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

}  // namespace

std::string groupOf(const std::string& name, int depth) {
  // The components before the last one, at most `depth` of them.
  size_t end = std::string::npos;
  for (size_t pos = 0, d = 0; d < size_t(std::max(depth, 1)); ++d) {
    const size_t dot = name.find('.', pos);
    if (dot == std::string::npos) break;
    end = dot;
    pos = dot + 1;
  }
  if (end == std::string::npos) return name;
  // Never the whole name: a leaf's group is at most its parent.
  const size_t last = name.rfind('.');
  return name.substr(0, std::min(end, last));
}

std::vector<Case> buildCatalogue(const CatalogueOptions& o) {
  std::vector<Case> out;
  if (o.corpus) {
    std::set<std::string> names;
    for (const std::string& dir : o.corpus_dirs.empty() ? defaultCorpusDirs() : o.corpus_dirs) {
      std::error_code ec;
      if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "scene corpus directory not found");
      std::vector<fs::path> files;
      // The error_code forms: an unreadable folder is bad input, not a filesystem_error.
      fs::directory_iterator it(dir, ec), end;
      for (; !ec && it != end; it.increment(ec)) {
        std::error_code entry_ec;
        if (it->is_regular_file(entry_ec) && it->path().extension() == ".json") files.push_back(it->path());
      }
      if (ec) throw InputError(dir, "", "cannot list the scene corpus directory: " + ec.message());
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) addSceneFile(f, "corpus", true, out, names);
    }
  }
  if (o.families) {
    const std::vector<Feature>& fs = features();
    const std::vector<int> baseline(fs.size(), 0);
    auto add = [&](const std::string& name, const GeneratedScene& g) {
      out.push_back(Case{name, buildScene(g, name), g.mesh, ""});
    };
    add("lighting.baseline", generatedScene(baseline, o.image));
    for (size_t k = 0; k < fs.size(); ++k)
      for (size_t l = 1; l < fs[k].levels.size(); ++l)
        add("lighting." + fs[k].name + "." + fs[k].levels[l].name, generatedScene(oneFeatureLevels(k, l), o.image));
    // The spot cone's edge crossing a plane, at exponents whose factor jumps from 1,
    // cos^1 and cos^128 of the cutoff to 0 there (docs/lighting-facts.md §7).
    for (int e : {0, 1, 128}) {
      GeneratedScene g = generatedScene(baseline, o.image);
      g.mesh = {{"type", "plane"}, {"level", 6}, {"colors", "position"}};
      const LightingState defaults = defaultLightingState();
      g.state.lights = defaults.lights;
      Light& l = g.state.lights[0];
      l.enabled = true;
      l.ambient = glFloat(glm::dvec4(0.1, 0.1, 0.1, 1));
      l.diffuse = l.specular = glm::dvec4(1, 1, 1, 1);
      l.position = glFloat(glm::dvec4(0.1, 0.0, 2.0, 1));
      l.spot_direction = glFloat(glm::dvec3(0.0, 0.05, -1.0));
      l.spot_cutoff = 20;
      l.spot_exponent = e;
      add("lighting.spot.cutoff_edge.exp" + std::to_string(e), g);
    }
    // A plane seen from behind, lit from the far side, shininess 0: n.VP > 0 >= n.h at
    // every sample, where 0^0 = 1 matters (docs/lighting-facts.md §6, the first bug class).
    {
      std::vector<int> lv = baseline;
      for (size_t k = 0; k < fs.size(); ++k)
        for (size_t l = 0; l < fs[k].levels.size(); ++l)
          if ((fs[k].name == "geometry" && fs[k].levels[l].name == "plane_back") ||
              (fs[k].name == "shininess" && fs[k].levels[l].name == "s0"))
            lv[k] = int(l);
      GeneratedScene g = generatedScene(lv, o.image);
      for (Light& light : g.state.lights)
        if (light.enabled) light.position.z = -light.position.z;  // to the far side
      add("lighting.shininess.s0_backlit", g);
    }
    // Colour material tracking the specular colour of one face only: the face that
    // tracks shows its highlight in the vertex colour, the other keeps its material
    // (the back face lit two-sided, on the open hemisphere's inside).
    for (const char* face : {"front", "back"}) {
      std::vector<int> lv = baseline;
      auto level = [&](const char* feature, const char* value) {
        for (size_t k = 0; k < fs.size(); ++k)
          for (size_t l = 0; l < fs[k].levels.size(); ++l)
            if (fs[k].name == feature && fs[k].levels[l].name == value) lv[k] = int(l);
      };
      level("color_material.mode", "specular");
      level("color_material.face", face);
      if (std::string(face) == "back") level("two_side", "on"), level("geometry", "hemisphere");
      add(std::string("lighting.color_material.specular_") + face, generatedScene(lv, o.image));
    }
    std::vector<int> counts;
    for (const Feature& ft : fs) counts.push_back(int(ft.levels.size()));
    const std::vector<std::vector<int>> rows = pairwiseRows(counts);
    for (size_t r = 0; r < rows.size(); ++r) {
      char num[32];
      std::snprintf(num, sizeof num, "%03zu", r);
      add(std::string("pairwise.") + num, generatedScene(rows[r], o.image));
    }
  }
  if (o.random > 0)
    for (Case& c : randomCases(o.seed, o.random, o.image)) out.push_back(std::move(c));
  return out;
}

std::vector<Case> sceneFileCases(const std::vector<std::string>& paths, const std::string& prefix) {
  std::vector<Case> out;
  std::set<std::string> names;
  for (const std::string& p : paths) addSceneFile(p, prefix, false, out, names);
  return out;
}

Scene materialize(const Case& c) {
  Scene s = c.scene;
  s.name = c.name;
  return s;
}

namespace {

/// Why `glob` selects nothing, with the nearest group of case names: the glob's literal
/// part (up to its first wildcard) against every dotted prefix of the names
/// ("lighting.spoot.*" -> "lighting.spot.*", and three of its cases).
std::string noCaseReason(const std::string& glob, const std::vector<Case>& all) {
  std::string literal = glob.substr(0, glob.find_first_of("*?["));
  while (!literal.empty() && literal.back() == '.') literal.pop_back();
  std::set<std::string> prefixes;
  for (const Case& c : all)
    for (size_t dot = c.name.find('.'); ; dot = c.name.find('.', dot + 1)) {
      prefixes.insert(c.name.substr(0, dot));
      if (dot == std::string::npos) break;
    }
  const std::vector<std::string_view> known(prefixes.begin(), prefixes.end());
  const std::string near = literal.empty() ? "" : scene_detail::nearestName(literal, known);
  std::string reason = "matches no case (see `glparity list`)";
  if (near.empty()) return reason;
  std::string examples;
  size_t n = 0;
  for (const Case& c : all)
    if (c.name == near || c.name.rfind(near + ".", 0) == 0) {
      if (n < 3) examples += (examples.empty() ? "" : ", ") + c.name;
      ++n;
    }
  const std::string suggestion = prefixes.count(near) && n > 1 ? near + ".*" : near;
  return reason + "; did you mean '" + suggestion + "'? (" + std::to_string(n) + " case" + (n == 1 ? "" : "s") +
         (n ? ": " + examples + (n > 3 ? ", ..." : "") : "") + ")";
}

}  // namespace

std::vector<Case> selectCases(std::vector<Case> all, const std::vector<std::string>& include,
                              const std::vector<std::string>& exclude, const std::string& list_file) {
  std::vector<std::string> listed;
  if (!list_file.empty()) {
    std::istringstream in(readText(list_file, "case list"));
    std::string line;
    while (std::getline(in, line)) {
      const size_t hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      line = trim(line);
      if (line.empty()) continue;
      bool any = false;
      for (const Case& c : all) any = any || fnmatch(line.c_str(), c.name.c_str(), 0) == 0;
      if (!any) throw InputError(list_file, line, noCaseReason(line, all));
      listed.push_back(line);
    }
  }
  // A glob that selects nothing is a mistake (a typo would otherwise run zero cases and pass).
  for (const std::string& glob : include) {
    bool any = false;
    for (const Case& c : all) any = any || fnmatch(glob.c_str(), c.name.c_str(), 0) == 0;
    if (!any) throw InputError("--include", glob, noCaseReason(glob, all));
  }
  std::vector<Case> out;
  for (Case& c : all) {
    const bool in = (include.empty() && list_file.empty()) || matchesAny(c.name, include) || matchesAny(c.name, listed);
    if (in && !matchesAny(c.name, exclude)) out.push_back(std::move(c));
  }
  if (out.empty() && !all.empty()) {
    std::string globs;
    for (const std::string& g : exclude) globs += (globs.empty() ? "" : ",") + g;
    throw InputError("--exclude", globs, "leaves no case of the selection to run");
  }
  return out;
}

std::vector<Case> shardCases(const std::vector<Case>& cases, size_t index, size_t count) {
  if (count == 0 || index >= count)
    throw InputError("--shard", std::to_string(index) + "/" + std::to_string(count),
                     "the shard index must be in [0, count) and the count at least 1");
  std::vector<Case> out;
  for (size_t i = index; i < cases.size(); i += count) out.push_back(cases[i]);
  return out;
}

}  // namespace glp::cases
