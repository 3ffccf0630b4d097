#!/usr/bin/env python3
"""Installs the build into a temporary prefix and runs the installed glparity from a
folder outside the source tree: it must find its data (the default scene, the bunny)
under <prefix>/share/glparity and its image module under <prefix>/lib/glparity; the
installed glparity-cases lists the installed corpus, and a project of its own takes a
scene folder as ctest tests through find_package(glparity) (docs/runners.md).

  check_install.py CMAKE BUILD_DIR
Exit status 0 when every check holds, 1 otherwise (each failure printed).
"""
import json
import os
import subprocess
import sys
import tempfile


def check_cases(cmake, prefix, tmp, env):
    """The installed glparity-cases, and find_package(glparity) in a project of its own
    whose scene folder glparity_add_scene_tests turns into ctest tests."""
    cases = os.path.join(prefix, "bin", "glparity-cases")
    if not os.path.exists(cases):
        return ["not installed: bin/glparity-cases"]
    failures = []
    r = subprocess.run([cases, "--gtest_list_tests", "--glp-backends=reference-float", "--glp-include=corpus.*"],
                       cwd=tmp, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0 or r.stdout.count("__referenceFloat") < 40:
        failures.append("installed glparity-cases does not list the installed corpus: %s" % r.stdout[-2000:])
    project = os.path.join(tmp, "downstream")
    os.makedirs(os.path.join(project, "scenes"))
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "..", "runners", "scenes", "spot_small.json")) as f, \
            open(os.path.join(project, "scenes", "spot_small.json"), "w") as g:
        g.write(f.read())
    with open(os.path.join(project, "CMakeLists.txt"), "w") as f:
        f.write("cmake_minimum_required(VERSION 3.20)\nproject(downstream NONE)\nenable_testing()\n"
                "find_package(glparity REQUIRED)\n"
                "glparity_add_scene_tests(Mine scenes BACKENDS reference-float)\n")
    build = os.path.join(project, "build")
    r = subprocess.run([cmake, "-S", project, "-B", build, "-DCMAKE_PREFIX_PATH=" + prefix], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        return failures + ["find_package(glparity) in a project of its own fails: %s" % r.stdout[-2000:]]
    ctest = os.path.join(os.path.dirname(cmake), "ctest")
    r = subprocess.run([ctest, "--test-dir", build, "--output-on-failure"], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0 or "Mine.Corpus.spot_small__referenceFloat" not in r.stdout or \
            "100% tests passed, 0 tests failed out of 1" not in r.stdout:
        failures.append("glparity_add_scene_tests in a project of its own: %s" % r.stdout[-2000:])
    return failures


def main():
    cmake, build = sys.argv[1], sys.argv[2]
    failures = []
    with tempfile.TemporaryDirectory(prefix="glparity-install-") as tmp:
        prefix = os.path.join(tmp, "prefix")
        subprocess.run([cmake, "--install", build, "--prefix", prefix], check=True, stdout=subprocess.DEVNULL)
        exe = os.path.join(prefix, "bin", "glparity")
        for rel in ("bin/glparity", "share/glparity/scenes/default.json", "share/glparity/scenes/bunny.json",
                    "share/glparity/tests/scenes", "share/doc/glparity/README.md", "share/doc/glparity/LICENSE"):
            if not os.path.exists(os.path.join(prefix, rel)):
                failures.append("not installed: " + rel)
        modules = [f for d, _, fs in os.walk(os.path.join(prefix, "lib")) for f in fs if f == "libglparity_oiio.so"]
        if len(modules) != 1:
            failures.append("the image module is not installed once under lib/: %r" % modules)
        work = os.path.join(tmp, "work")
        os.makedirs(work)
        env = dict(os.environ)
        env.pop("GLP_DATA_DIR", None)
        env.pop("GLP_IMAGE_MODULE", None)
        r = subprocess.run([exe, "run", "--backends", "reference-float", "--out", "out", "--json", "r.json", "-q"],
                           cwd=work, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0:
            failures.append("installed `glparity run` exited %d: %s" % (r.returncode, r.stdout))
        else:
            j = json.load(open(os.path.join(work, "r.json")))
            scene = j["cases"][0]["scene_path"]
            want = os.path.join(prefix, "share", "glparity", "scenes", "default.json")
            if os.path.realpath(scene) != os.path.realpath(want):
                failures.append("the default scene came from %s, not the installed %s" % (scene, want))
            pngs = [f for d, _, fs in os.walk(os.path.join(work, "out")) for f in fs if f.endswith(".png")]
            if not pngs:
                failures.append("the installed glparity wrote no images (its image module)")
        r = subprocess.run([exe, "list", "corpus.*"], cwd=work, env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0 or len(r.stdout.splitlines()) < 40:
            failures.append("installed `glparity list 'corpus.*'` does not list the installed corpus: %s" % r.stdout[-2000:])
        failures += check_cases(cmake, prefix, tmp, env)
    for f in failures:
        print("install check: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
