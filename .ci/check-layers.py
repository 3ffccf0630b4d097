#!/usr/bin/env python3
"""The layer rules of docs/architecture.md, checked over the sources.

  python3 .ci/check-layers.py [ROOT]      # check the tree at ROOT (default: this checkout)
  python3 .ci/check-layers.py --self-test # plant each forbidden edge in a copy; each must be refused

The build already refuses most upward includes (a layer's include root holds only the
layers it links). This check covers what a compiler cannot see, and says which rule a
line breaks:

  unqualified-include  an include of a project header that does not name its folder
  layer-edge           an include that points up or sideways (the table ALLOWED below)
  evaluator-cast       dynamic_cast to a concrete evaluator outside src/gl/
  id-prefix            an evaluator's kind read from its id ("ff-", "glsl-", ...) outside src/gl/
  driver-in-id         a driver or family name ("llvmpipe", "softpipe", "gles1-fixed") searched for
                       in a string outside src/gl/ (an evaluator's traits say it: Backend::traits)
  status-from-text     a status (crash, timeout) searched for in a message
  status-as-string     an outcome compared as a string outside the files that read and write
                       JSON, JUnit and CSV (core/outcome.cpp spells them)

Exit status: 0 clean, 1 a rule broken (each line printed as FILE:LINE: rule: text).
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# folder -> the folders its files may include (itself included).
BELOW_TOOLS = {"gl", "judge", "report", "core", "glsl", "reference"}
ALLOWED = {
    "reference": {"reference"},
    "glsl": {"glsl", "reference"},
    "core": {"core", "reference"},
    "judge": {"judge", "core", "reference"},
    "gl": {"gl", "core", "glsl", "reference"},
    "report": {"report", "judge", "core", "reference"},
    "cli": None,  # the top: anything
}
TOOLS = ["sweep", "stability", "timing", "teach", "gl_errors"]
for t in TOOLS:
    ALLOWED["tools/" + t] = {"tools/" + t} | BELOW_TOOLS
# cases: glparity-cases, the second executable (GoogleTest tests of the sweep's cases):
# beside cli at the top, but it takes the sweep only.
ALLOWED["cases"] = {"cases", "tools/sweep"} | BELOW_TOOLS
# Headers generated at build time (not in the tree), by the folder that includes them.
GENERATED = {"glsl": {"glsl_sources.hpp"}}
# The files that read or write the outcome's spelling (JSON, JUnit, CSV, failures file).
OUTCOME_SPELLERS = {"src/core/outcome.cpp",
                    # renders the stability verdicts of the JSON it reads (tools/stability spells them)
                    "src/report/html_tables.cpp"}

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
CAST = re.compile(r"dynamic_cast\s*<\s*(?:const\s+)?([\w:]*)")
# A quoted prefix may end in ':' ("user-glsl:", "ff-egl-device:"): an id's kind all the same.
ID_PREFIX = re.compile(
    r'(rfind|find|starts_with|compare|substr|rfind)\s*\([^;]*"(ff|glsl|reference|user-glsl)(-[a-z0-9-]*)?:?"'
    r'|"(ff|glsl|reference|user-glsl)(-[a-z0-9-]*)?:?"\s*[^;]*\.(rfind|starts_with)\s*\(')
# A driver or family read from an id or a renderer string: find / rfind / starts_with /
# ends_with / contains with one of these names quoted.
DRIVER_IN_ID = re.compile(
    r'(find|rfind|starts_with|ends_with|contains)\s*\([^;]*"[^"]*(llvmpipe|softpipe|gles1-fixed|gles1|gles2|osmesa|egl)[^"]*"')
STATUS_FROM_TEXT = re.compile(r'find\s*\(\s*"[^"]*(crash|signal|timed out|timeout|hung)[^"]*"', re.I)
STATUS_AS_STRING = re.compile(r'[=!]=\s*"(pass|fail|skip|n/a|deviation|crash|timeout)"'
                              r'|"(pass|fail|skip|n/a|deviation|crash|timeout)"\s*[=!]=')


def folder_of(rel):
    """'src/judge/compare.cpp' -> 'judge'; 'src/tools/sweep/x.cpp' -> 'tools/sweep'."""
    parts = rel.split("/")
    if parts[0] in ("reference", "glsl"):
        return parts[0]
    if parts[0] == "src" and len(parts) >= 3:
        if parts[1] == "tools" and len(parts) >= 4:
            return "tools/" + parts[2]
        return parts[1]
    return None


def sources(root):
    for top in ("reference", "glsl", "src"):
        for d, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if f.endswith((".cpp", ".hpp")):
                    p = os.path.join(d, f)
                    yield os.path.relpath(p, root), p


def include_folder(name):
    parts = name.split("/")
    if parts[0] == "tools" and len(parts) >= 3:
        return "tools/" + parts[1]
    return parts[0] if len(parts) >= 2 else None


def check(root):
    problems = []
    edges = set()
    for rel, path in sources(root):
        here = folder_of(rel)
        if here is None or here not in ALLOWED:
            problems.append("%s:1: layer-edge: a folder with no place in the layers" % rel)
            continue
        comment_block = False
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                code = line.split("//", 1)[0]
                m = INCLUDE.match(line)
                if m:
                    name = m.group(1)
                    there = include_folder(name)
                    if there is None:
                        if name not in GENERATED.get(here, set()):
                            problems.append("%s:%d: unqualified-include: %s" % (rel, n, line.strip()))
                        continue
                    if there not in ALLOWED:
                        problems.append("%s:%d: unqualified-include: %s names no layer" % (rel, n, name))
                        continue
                    if ALLOWED[here] is not None and there not in ALLOWED[here]:
                        problems.append("%s:%d: layer-edge: %s may not include %s (%s)" %
                                        (rel, n, here, there, name))
                    if there != here:
                        edges.add((here, there))
                    continue
                if here != "gl":
                    for c in CAST.finditer(code):
                        name = c.group(1).split("::")[-1]
                        if name.endswith("Backend") and name != "Backend":
                            problems.append("%s:%d: evaluator-cast: %s" % (rel, n, line.strip()))
                    if ID_PREFIX.search(code):
                        problems.append("%s:%d: id-prefix: %s" % (rel, n, line.strip()))
                    if DRIVER_IN_ID.search(code):
                        problems.append("%s:%d: driver-in-id: %s" % (rel, n, line.strip()))
                if STATUS_FROM_TEXT.search(code):
                    problems.append("%s:%d: status-from-text: %s" % (rel, n, line.strip()))
                if rel not in OUTCOME_SPELLERS and STATUS_AS_STRING.search(code):
                    problems.append("%s:%d: status-as-string: %s" % (rel, n, line.strip()))
    # No cycle between folders (the table forbids one; this guards the table itself).
    graph = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)
    state = {}

    def visit(v, stack):
        state[v] = 1
        for w in graph.get(v, ()):
            if state.get(w) == 1:
                problems.append("cycle: %s" % " -> ".join(stack + [v, w]))
            elif not state.get(w):
                visit(w, stack + [v])
        state[v] = 2

    for v in list(graph):
        if not state.get(v):
            visit(v, [])
    return problems


PLANTS = [
    # (rule, file, line planted after the first line)
    ("layer-edge", "src/core/scene.cpp", '#include "judge/compare.hpp"'),
    ("layer-edge", "src/judge/check.cpp", '#include "gl/backend_fixed.hpp"'),
    ("layer-edge", "src/report/report.cpp", '#include "gl/common_worker.hpp"'),
    ("layer-edge", "src/tools/sweep/sweep.cpp", '#include "tools/teach/teach_common.hpp"'),
    ("layer-edge", "reference/terms.cpp", '#include "core/scene.hpp"'),
    ("layer-edge", "glsl/glsl_generator.cpp", '#include "core/scene.hpp"'),
    ("unqualified-include", "src/judge/compare.cpp", '#include "tolerance.hpp"'),
    ("evaluator-cast", "src/tools/timing/timing_run.cpp",
     "static void f(glp::Backend* b) { (void)dynamic_cast<glp::gl::FixedFunctionBackend*>(b); }"),
    ("id-prefix", "src/cli/cmd_run.cpp",
     'static bool isFf(const std::string& id) { return id.rfind("ff-", 0) == 0; }'),
    ("id-prefix", "src/tools/sweep/sweep_backends.cpp",
     'static bool isUser(const std::string& id) { return id.rfind("user-glsl:", 0) == 0; }'),
    ("id-prefix", "src/tools/stability/stability_catalogue.cpp",
     'static bool onDevice(const std::string& id) { return id.starts_with("ff-egl-device:"); }'),
    ("driver-in-id", "src/judge/deviations.cpp",
     'static bool onLlvmpipe(const std::string& id) { return id.find("llvmpipe") != std::string::npos; }'),
    ("driver-in-id", "src/tools/timing/timing_run.cpp",
     'static bool fixedPoint(const std::string& v) { return v.find("-gles1-fixed-") != std::string::npos; }'),
    ("status-from-text", "src/tools/sweep/sweep.cpp",
     'static bool crashed(const std::string& m) { return m.find("crashed with signal") != std::string::npos; }'),
    ("status-as-string", "src/tools/sweep/sweep_output.cpp",
     'static bool passed(const std::string& s) { return s == "pass"; }'),
]


def self_test():
    failures = []
    with tempfile.TemporaryDirectory(prefix="glp-layers-") as tmp:
        for top in ("reference", "glsl", "src"):
            shutil.copytree(os.path.join(HERE, top), os.path.join(tmp, top))
        base = check(tmp)
        if base:
            failures.append("the unmodified tree is refused: %s" % base[0])
        for rule, rel, planted in PLANTS:
            path = os.path.join(tmp, rel)
            with open(path) as f:
                original = f.read()
            lines = original.split("\n")
            with open(path, "w") as f:
                f.write("\n".join(lines[:1] + [planted] + lines[1:]))
            got = [p for p in check(tmp) if p.startswith(rel + ":2: " + rule + ":")]
            if not got:
                failures.append("%s planted in %s was not refused (%s)" % (rule, rel, planted))
            else:
                print("refused as it should be: " + got[0])
            with open(path, "w") as f:
                f.write(original)
    for f in failures:
        print("self-test: " + f)
    return 1 if failures else 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        return self_test()
    root = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else HERE
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print("check-layers: %d rule(s) broken (docs/architecture.md says what each folder may include)"
              % len(problems))
        return 1
    print("check-layers: every include points down, no evaluator kind read from outside src/gl/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
