// What the stability tests share: the catalogue built once, its cases and analyses by
// name, a perfect float evaluator's output, and scratch directories.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/stability/stability.hpp"

namespace glp::stability::test_util {

namespace fs = std::filesystem;

inline const std::vector<Case>& cat() {
  static const std::vector<Case> c = catalogue();
  return c;
}

inline const Case& byName(const std::string& name) {
  for (const Case& c : cat())
    if (c.name == name) return c;
  throw std::runtime_error("no case " + name);
}

inline const CaseAnalysis& analysisOf(const std::string& name) {
  static std::map<std::string, std::shared_ptr<CaseAnalysis>> cache;
  auto& p = cache[name];
  if (!p) p = analyze(byName(name));
  return *p;
}

inline size_t termIndex(const ref::SampleEvaluation<double>& ev, TermKind k, int light) {
  for (size_t t = 0; t < ev.terms.size(); ++t)
    if (ev.terms[t].kind == k && (k == TermKind::Sum || ev.terms[t].light == light)) return t;
  throw std::runtime_error("no such term");
}

/// The double reference rounded to float, in makePasses order: a perfect float evaluator.
inline RenderOutput perfect(const Case& c) {
  const auto ev = ref::evaluateSamples<double>(c.scene.state, c.scene.eyeFromObject, c.samples, 1);
  RenderOutput o;
  for (const auto& v : ev.values) {
    std::vector<float> f(v.size());
    for (size_t i = 0; i < v.size(); ++i) f[i] = float(v[i]);
    o.passes.push_back(f);
  }
  return o;
}

inline size_t sampleWithLabel(const Case& c, const std::string& label) {
  for (size_t i = 0; i < c.notes.size(); ++i)
    if (c.notes[i].label == label) return i;
  throw std::runtime_error("no sample " + label + " in " + c.name);
}

/// A fresh scratch directory (with meshes/) for one test.
inline fs::path tempDir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("glp-stability-" + tag + "-" + std::to_string(::getpid()));
  fs::create_directories(d / "meshes");
  return d;
}

inline void write(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

}  // namespace glp::stability::test_util
