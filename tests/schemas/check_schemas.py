#!/usr/bin/env python3
"""Every machine-readable output validates against its documented schema (docs/schemas.md).

  check_schemas.py BUILD_DIR

Runs `run --json` (samples, --mode both, --mode mesh), `run --gl-errors --json`,
`sweep --json --junit --csv` (passing, failing, flaky and skipped results), `sweep --coverage`'s
coverage.json, `stability --json`
and `timing --json` on small inputs, and validates each file against docs/schemas/:
JSON Schema 2020-12 for the JSON, XML Schema for the JUnit, the CSV row schema for every
CSV row (the header in the schema's order). Then checks what a schema cannot: the JUnit's
counts and times add up and agree with the sweep's JSON, the CSV has one row per result.
Finally each schema must refuse a document with a key removed and one with an unknown key
(or the validation would prove nothing).

Exit status: 0 all valid, 1 a check failed (each printed), 77 no GL context can be made
here (skipped; with GLP_REQUIRE_GL=1 a failure instead).
"""
import copy
import csv
import io
import json
import os
import subprocess
import sys
import tempfile

import jsonschema
from lxml import etree

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import gl_probe  # noqa: E402  (tests/gl_probe.py)
SCHEMAS = os.path.join(ROOT, "docs", "schemas")
failures = []


def fail(what):
    failures.append(what)
    print("FAIL: " + what)


def load_schema(name):
    with open(os.path.join(SCHEMAS, name)) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    return schema


def errors_of(schema, doc):
    v = jsonschema.Draft202012Validator(schema)
    return sorted(v.iter_errors(doc), key=lambda e: list(e.absolute_path))


def validate(name, schema, doc):
    errs = errors_of(schema, doc)
    for e in errs[:5]:
        fail("%s: %s at /%s" % (name, e.message[:300], "/".join(str(p) for p in e.absolute_path)))
    return not errs


def refuses(name, schema, doc, path):
    """The schema must refuse `doc` with the key at `path` removed, and with an unknown key there."""
    broken = copy.deepcopy(doc)
    obj = broken
    for p in path[:-1]:
        obj = obj[p]
    del obj[path[-1]]
    if not errors_of(schema, broken):
        fail("%s: the schema accepts a document without %s" % (name, "/".join(map(str, path))))
    extra = copy.deepcopy(doc)
    obj = extra
    for p in path[:-1]:
        obj = obj[p]
    obj["undocumented_key"] = 1
    if not errors_of(schema, extra):
        fail("%s: the schema accepts an undocumented key beside %s" % (name, "/".join(map(str, path))))


def run(exe, args, cwd, ok=(0,)):
    r = subprocess.run([exe] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode not in ok:
        fail("glparity %s exited %d (expected %s):\n%s" % (" ".join(args), r.returncode, ok, r.stdout[-2000:]))
    return r


def read_json(path):
    with open(path) as f:
        return json.load(f)


def main():
    build = os.path.abspath(sys.argv[1])
    exe = os.path.join(build, "glparity")
    status = gl_probe.without_gl(build, "schemas")
    if status is not None:
        return status

    run_schema = load_schema("run.schema.json")
    sweep_schema = load_schema("sweep.schema.json")
    csv_schema = load_schema("sweep.csv.schema.json")
    gle_schema = load_schema("gl-errors.schema.json")
    stab_schema = load_schema("stability.schema.json")
    timing_schema = load_schema("timing.schema.json")
    junit_schema = etree.XMLSchema(etree.parse(os.path.join(SCHEMAS, "junit.xsd")))
    scene = os.path.join(ROOT, "tests", "scenes", "directional.json")

    with tempfile.TemporaryDirectory(prefix="glparity-schemas-") as tmp:
        # run: the default scene on the default evaluators; both modes; mesh alone.
        run(exe, ["run", "--json", "run.json", "-q"], tmp)
        run(exe, ["run", scene, "--mode", "both", "--backends", "ff-osmesa-llvmpipe", "--json", "both.json", "-q"], tmp)
        run(exe, ["run", scene, "--mode", "mesh", "--backends", "ff-osmesa-llvmpipe", "--json", "mesh.json", "-q"], tmp)
        docs = {n: read_json(os.path.join(tmp, n)) for n in ("run.json", "both.json", "mesh.json")}
        for n, d in docs.items():
            validate(n, run_schema, d)
        d = docs["run.json"]
        if not any(b["mesa_version"] for b in d["backends"]):
            fail("run.json: no evaluator names its Mesa version")
        refuses("run.json", run_schema, d, ["tool_version"])
        refuses("run.json", run_schema, d, ["results", 0, "tolerance"])
        refuses("run.json", run_schema, d, ["backends", 0, "renderer"])

        # run --gl-errors
        run(exe, ["run", "--gl-errors", "--backends", "ff-osmesa-llvmpipe", "--json", "gle.json", "-q"], tmp)
        gle = read_json(os.path.join(tmp, "gle.json"))
        validate("gle.json", gle_schema, gle)
        refuses("gle.json", gle_schema, gle, ["timestamp"])

        # sweep: passes, a planted bug's failures (one of them named a known flake), an
        # evaluator that cannot run (exit 3).
        with open(os.path.join(tmp, "flakes.txt"), "w") as f:
            f.write("# one of the planted bug's failures, as if it were flaky\n^lighting\\.attenuation\\.linear \\[glsl-\n")
        r = run(exe, ["sweep", "--flakes", "flakes.txt", "--include", "corpus.directional*,lighting.attenuation.*", "--random", "2",
                      "--seed", "7", "--backends",
                      "ff-osmesa-llvmpipe,glsl-vertex-llvmpipe+bug-attenuation-off-ambient,ff-egl-device:no-such-device",
                      "--reduce", "none", "--images", "1", "--out", "sw", "--json", "s.json", "--junit", "s.xml",
                      "--csv", "s.csv", "-q"], tmp, ok=(1, 3))
        s = read_json(os.path.join(tmp, "s.json"))
        validate("s.json", sweep_schema, s)
        summary = s["summary"]
        for outcome in ("pass", "fail", "skip", "flake"):
            if summary[outcome] == 0:
                fail("s.json: the sweep meant to cover %s results has none: %r" % (outcome, summary))
        if s["selection"]["seed"] != 7:
            fail("s.json: selection.seed is %r, not 7" % s["selection"]["seed"])
        refuses("s.json", sweep_schema, s, ["command"])
        refuses("s.json", sweep_schema, s, ["cases", 0, "evaluators", 0, "outcome"])
        failing = [e for c in s["cases"] for e in c["evaluators"] if e["failures"]]
        if not failing:
            fail("s.json: no result lists its failing terms")
        else:
            refuses("s.json", sweep_schema, s, ["cases", s["cases"].index(next(c for c in s["cases"] if any(
                e["failures"] for e in c["evaluators"]))), "evaluators", 0, "failures"])

        # JUnit: the schema, then what it cannot say.
        xml = etree.parse(os.path.join(tmp, "s.xml"))
        if not junit_schema.validate(xml):
            for e in list(junit_schema.error_log)[:5]:
                fail("s.xml: line %d: %s" % (e.line, e.message))
        root = xml.getroot()
        suites = root.findall("testsuite")
        total_time = sum(float(t.get("time")) for t in suites)
        if abs(total_time - float(root.get("time"))) > 1e-3:
            fail("s.xml: <testsuites time=%s> is not the sum of its suites' times (%.4f)" % (root.get("time"), total_time))
        for t in suites:
            cases_time = sum(float(c.get("time")) for c in t.findall("testcase"))
            if abs(cases_time - float(t.get("time"))) > 1e-3:
                fail("s.xml: suite %s time %s is not the sum of its test cases' (%.4f)" % (t.get("name"), t.get("time"), cases_time))
            if int(t.get("tests")) != len(t.findall("testcase")):
                fail("s.xml: suite %s says tests=%s but holds %d" % (t.get("name"), t.get("tests"), len(t.findall("testcase"))))
            props = {p.get("name"): p.get("value") for p in t.find("properties")}
            for key in ("glparity.tool_version", "glparity.command", "glparity.started_utc", "glparity.seed",
                        "glparity.renderer.ff-osmesa-llvmpipe"):
                if key not in props:
                    fail("s.xml: suite %s lacks the property %s" % (t.get("name"), key))
            if props.get("glparity.tool_version") != s["tool_version"] or props.get("glparity.started_utc") != s["started"]:
                fail("s.xml: suite %s's provenance differs from the JSON's" % t.get("name"))
        if int(root.get("tests")) != summary["total"]:
            fail("s.xml: tests=%s, the JSON counts %d results" % (root.get("tests"), summary["total"]))
        if int(root.get("failures")) != summary["fail"] + summary["deviation"]:
            fail("s.xml: failures=%s, the JSON counts %d" % (root.get("failures"), summary["fail"] + summary["deviation"]))
        if int(root.get("skipped")) != summary["skip"] + summary["n/a"]:
            fail("s.xml: skipped=%s, the JSON counts %d" % (root.get("skipped"), summary["skip"] + summary["n/a"]))
        if root.get("timestamp") + "Z" != s["started"]:
            fail("s.xml: timestamp %s is not the sweep's start %s" % (root.get("timestamp"), s["started"]))
        # A suite without its timestamp is refused.
        broken = copy.deepcopy(xml)
        del broken.getroot().find("testsuite").attrib["timestamp"]
        if junit_schema.validate(broken):
            fail("junit.xsd accepts a <testsuite> without a timestamp")

        # CSV: the header in the schema's order, every row valid, one per result.
        with open(os.path.join(tmp, "s.csv"), newline="") as f:
            rows = list(csv.reader(f))
        if rows[0] != csv_schema["required"]:
            fail("s.csv: header %r is not the schema's %r" % (rows[0], csv_schema["required"]))
        for i, row in enumerate(rows[1:], 2):
            if not validate("s.csv line %d" % i, csv_schema, dict(zip(rows[0], row))):
                break
        if len(rows) - 1 != summary["total"]:
            fail("s.csv: %d rows, the JSON counts %d results" % (len(rows) - 1, summary["total"]))
        if not errors_of(csv_schema, dict(zip(rows[0], rows[1][:-1]))):
            fail("sweep.csv.schema.json accepts a row without its last column")

        # sweep --coverage: OUT/coverage.json, on two family cases.
        cov_schema = load_schema("coverage.schema.json")
        run(exe, ["sweep", "--no-corpus", "--include", "lighting.baseline,lighting.spot.cutoff.c45", "--backends",
                  "reference-float", "--coverage", "--out", "cov", "-q"], tmp)
        cov = read_json(os.path.join(tmp, "cov", "coverage.json"))
        validate("coverage.json", cov_schema, cov)
        if not cov.get("unobserved"):
            fail("coverage.json: two cases meant to leave sides unobserved leave none")
        refuses("coverage.json", cov_schema, cov, ["decisions", 0, "sides", 0, "observable"])

        # stability and timing, on their smallest inputs.
        run(exe, ["stability", "--backends", "reference-float", "--cases", "shininess-0,magnitude-position",
                  "--out", "st", "--json", "st.json", "-q"], tmp)
        st = read_json(os.path.join(tmp, "st.json"))
        validate("st.json", stab_schema, st)
        refuses("st.json", stab_schema, st, ["host"])
        run(exe, ["timing", scene, "--backends", "reference-double,ff-osmesa-llvmpipe", "--repeats", "1",
                  "--warmup", "0", "--no-plot", "--json", "t.json", "-q"], tmp)
        t = read_json(os.path.join(tmp, "t.json"))
        validate("t.json", timing_schema, t)
        refuses("t.json", timing_schema, t, ["schema_version"])

    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("every output validates against docs/schemas/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
