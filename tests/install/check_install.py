#!/usr/bin/env python3
"""Installs the build into a temporary prefix and runs the installed glparity from a
folder outside the source tree: it must find its data (the default scene, the bunny)
under <prefix>/share/glparity and its image module under <prefix>/lib/glparity.

  check_install.py CMAKE BUILD_DIR
Exit status 0 when every check holds, 1 otherwise (each failure printed).
"""
import json
import os
import subprocess
import sys
import tempfile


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
    for f in failures:
        print("install check: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
