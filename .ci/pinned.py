#!/usr/bin/env python3
"""Pinned outputs: what `glparity run` and `glparity sweep` print for a fixed input, kept
in tests/pinned/ and compared after any change that must not change behaviour.

  python3 .ci/pinned.py check  BUILD_DIR   # run the commands, compare with tests/pinned/
  python3 .ci/pinned.py update BUILD_DIR   # run the commands, rewrite tests/pinned/

The commands (run from the repository root):
  glparity run tests/scenes/*.json scenes/default.json --no-images --json J
  glparity sweep --random 300 --seed 1 --jobs 1 --csv C --out D  (D/failures.txt, D/repro/)

What is compared: the run's JSON with every timing field (a key ending in "_ms") removed;
the sweep's CSV without its timing columns; the failures file; every reproducer the sweep
writes (the reduced scene JSON and the C program). Anything else differing fails, and the
first differences are printed with their JSON path or file and line.
Exit status: 0 identical, 1 different, 2 a command could not run, 77 no GL context can be
made here (skipped, with the reason; with GLP_REQUIRE_GL=1 that is a failure instead).
"""
import glob
import gzip
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import gl_probe  # noqa: E402  (tests/gl_probe.py)

PINNED = os.path.join(ROOT, "tests", "pinned")
CSV_TIMING = {"prepare_ms", "reference_ms", "case_wall_ms", "setup_ms", "render_ms",
              "readback_ms"}


# Where the run's JSON came from (when, on which host, by which command and version): not
# part of the result, and different on every run.
PROVENANCE = {"schema_version", "tool_version", "timestamp", "command", "host"}


def strip_timings(x):
    if isinstance(x, dict):
        return {k: strip_timings(v) for k, v in x.items() if not k.endswith("_ms")}
    if isinstance(x, list):
        return [strip_timings(v) for v in x]
    return x


def normalize_csv(text):
    import csv
    import io
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return ""
    keep = [i for i, name in enumerate(rows[0]) if name not in CSV_TIMING]
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    for r in rows:
        w.writerow([r[i] for i in keep if i < len(r)])
    return out.getvalue()


def run(cmd):
    p = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Exit 1 (a known deviation or a failure in the corpus) is part of what is pinned.
    if p.returncode not in (0, 1):
        sys.stderr.write("pinned: %s exited %d\n%s" % (" ".join(cmd), p.returncode, p.stderr))
        sys.exit(2)
    return p.returncode


def produce(build, tmp):
    """Runs the pinned commands; returns {relative name: normalized text}."""
    exe = os.path.join(build, "glparity")
    scenes = sorted(glob.glob(os.path.join("tests", "scenes", "*.json"), root_dir=ROOT))
    out = {}
    jpath = os.path.join(tmp, "run.json")
    rc = run([exe, "run", *scenes, "scenes/default.json", "--no-images", "--json", jpath, "-q"])
    with open(jpath) as f:
        doc = strip_timings(json.load(f))
    doc = {k: v for k, v in doc.items() if k not in PROVENANCE}
    out["run.exit"] = "%d\n" % rc
    out["run.json"] = json.dumps(doc, indent=1, sort_keys=True) + "\n"
    sdir = os.path.join(tmp, "sweep")
    cpath = os.path.join(tmp, "sweep.csv")
    # One case at a time: a persistent worker's context carries state from case to case,
    # and where Mesa deviates (colour material on the back face only) the wrong values it
    # gives depend on the case that worker ran before; in order, that case is always the same.
    rc = run([exe, "sweep", "--random", "300", "--seed", "1", "--csv", cpath, "--out", sdir,
              "--images", "0", "--jobs", "1", "-q"])
    out["sweep.exit"] = "%d\n" % rc
    with open(cpath) as f:
        out["sweep.csv"] = normalize_csv(f.read())
    with open(os.path.join(sdir, "failures.txt")) as f:
        out["sweep.failures.txt"] = f.read()
    for p in sorted(glob.glob(os.path.join(sdir, "repro", "*"))):
        with open(p) as f:
            out["repro/" + os.path.basename(p)] = f.read()
    # The output folder is a fresh temporary one each time; the files name it.
    return {k: v.replace(sdir, "<out>").replace(tmp, "<tmp>") for k, v in out.items()}


def load_pinned():
    out = {}
    for p in sorted(glob.glob(os.path.join(PINNED, "**", "*"), recursive=True)):
        if os.path.isdir(p) or p.endswith("README.md"):
            continue
        rel = os.path.relpath(p, PINNED)
        opener = gzip.open if rel.endswith(".gz") else open
        with opener(p, "rt") as f:
            out[rel[:-3] if rel.endswith(".gz") else rel] = f.read()
    return out


def first_json_difference(a, b, path="$"):
    if type(a) is not type(b):
        return "%s: %r != %r" % (path, a, b)
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return "%s.%s: only in %s" % (path, k, "pinned" if k in a else "new")
            d = first_json_difference(a[k], b[k], "%s.%s" % (path, k))
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return "%s: %d items pinned, %d now" % (path, len(a), len(b))
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_json_difference(x, y, "%s[%d]" % (path, i))
            if d:
                return d
        return None
    return None if a == b else "%s: pinned %r, now %r" % (path, a, b)


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("check", "update"):
        sys.stderr.write(__doc__)
        return 2
    build = os.path.abspath(sys.argv[2])
    # The pinned outputs come from the GL evaluators; without a context they cannot match.
    status = gl_probe.without_gl(build, "pinned", "ff-osmesa-llvmpipe,glsl-vertex-llvmpipe")
    if status is not None:
        return status
    with tempfile.TemporaryDirectory(prefix="glp-pinned-") as tmp:
        now = produce(build, tmp)
    if sys.argv[1] == "update":
        if os.path.isdir(PINNED):
            for p in glob.glob(os.path.join(PINNED, "**", "*"), recursive=True):
                if os.path.isfile(p) and not p.endswith("README.md"):
                    os.remove(p)
        for rel, text in now.items():
            dst = os.path.join(PINNED, rel)
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            if rel == "run.json":
                with gzip.GzipFile(dst + ".gz", "wb", mtime=0) as f:
                    f.write(text.encode())
            else:
                with open(dst, "w") as f:
                    f.write(text)
        print("pinned: wrote %d files to tests/pinned/" % len(now))
        return 0
    pinned = load_pinned()
    problems = []
    for rel in sorted(set(pinned) | set(now)):
        if rel not in now:
            problems.append("%s: pinned, not produced now" % rel)
        elif rel not in pinned:
            problems.append("%s: produced now, not pinned" % rel)
        elif pinned[rel] != now[rel]:
            if rel.endswith(".json"):
                d = first_json_difference(json.loads(pinned[rel]), json.loads(now[rel]))
                problems.append("%s: %s" % (rel, d or "formatting differs"))
            else:
                a, b = pinned[rel].splitlines(), now[rel].splitlines()
                for i in range(max(len(a), len(b))):
                    x = a[i] if i < len(a) else "<end>"
                    y = b[i] if i < len(b) else "<end>"
                    if x != y:
                        problems.append("%s line %d:\n  pinned: %s\n  now:    %s" % (rel, i + 1, x, y))
                        break
    if problems:
        print("pinned: %d of %d outputs differ from tests/pinned/:" % (len(problems), len(now)))
        for p in problems[:20]:
            print("  " + p)
        return 1
    print("pinned: all %d outputs identical to tests/pinned/ (timings aside)" % len(now))
    return 0


if __name__ == "__main__":
    sys.exit(main())
