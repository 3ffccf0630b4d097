#!/usr/bin/env python3
"""glparity-cases under the runners that run GoogleTest binaries, driven as they drive one.

  check_runners.py GLPARITY_CASES GLPARITY gtest      gtest's own flags: list, filter, brief,
                                                      repeat, shuffle, xml and json output
  check_runners.py GLPARITY_CASES GLPARITY deqp       deqp-runner's gtest mode: --gtest_list_tests
                                                      parsed as it parses it, groups run with
                                                      --gtest_filter=A:B:C, a crash and a hang
                                                      planted in the middle of groups
  check_runners.py GLPARITY_CASES GLPARITY parallel   gtest-parallel: one process per test, and
                                                      shards (gtest's, GitLab's, a Kubernetes
                                                      Indexed Job's variables) run side by side
  check_runners.py GLPARITY_CASES GLPARITY failures   a real failure, known deviation, n/a and an
                                                      evaluator's hang in the XML and JSON (GL)

Every mode but `failures` runs the float reference only (no GL). `failures` exits 77
(ctest: skipped) when the GL evaluators cannot run here, unless GLP_REQUIRE_GL is set.
deqp-runner (a Rust crate) and gtest-parallel (a Python script) are in neither Debian's
archive nor npm, so this script does what they do (docs/runners.md).
"""
import concurrent.futures
import json
import os
import re
import select
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

CASES, GLPARITY, MODE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), sys.argv[3]
FAILURES = []

# The variables that would shard or configure the runs below: a run sees only what it is given.
SCRUB = ("GTEST_", "CI_NODE_", "JOB_COMPLETION_INDEX", "GLP_SHARD_COUNT", "GLP_CASES_")
BASE_ENV = {k: v for k, v in os.environ.items() if not k.startswith(SCRUB)}


def check(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL: " + what)
    return cond


def run(args, env=None, timeout=300, cwd=None):
    e = dict(BASE_ENV)
    e.update(env or {})
    p = subprocess.run([CASES] + args, env=e, cwd=cwd or WORK, capture_output=True, text=True, timeout=timeout)
    return p


# --- what deqp-runner's gtest mode reads: the listing, the status lines ----------------
GROUP_RE = re.compile(r"(\S*\.)")
TEST_RE = re.compile(r"\s+(\S+)")
STATUS_RE = re.compile(r"^\[\s*(OK|FAILED|SKIPPED)\s*\] (\S+)")
RUN_RE = re.compile(r"^\[ RUN      \] (\S+)")


def parse_list(text):
    """--gtest_list_tests into full names, as deqp-runner reads it: a line holding a '.'
    is a suite ("Suite."), an indented one a test of the last suite."""
    names, group = [], None
    for line in text.splitlines():
        g = GROUP_RE.search(line)
        if g:
            group = g.group(1)
            continue
        t = TEST_RE.match(line)
        if t and group:
            names.append(group + t.group(1))
    return names


def listed(args, env=None):
    p = run(["--gtest_list_tests"] + args, env)
    check(p.returncode == 0, "--gtest_list_tests %s exits 0 (%d): %s" % (args, p.returncode, p.stderr))
    return parse_list(p.stdout)


def results_of(stdout):
    """The [ RUN ] / [ OK ] / [ FAILED ] / [ SKIPPED ] lines: name -> status, in order."""
    out = {}
    for line in stdout.splitlines():
        m = STATUS_RE.match(line)
        if m and m.group(2) in out and out[m.group(2)] == "running":
            out[m.group(2)] = {"OK": "pass", "FAILED": "fail", "SKIPPED": "skip"}[m.group(1)]
        r = RUN_RE.match(line)
        if r:
            out[r.group(1)] = "running"
    return out


def run_watched(args, env, idle_timeout):
    """Runs one group, reading its output as it comes; kills it when it prints nothing for
    `idle_timeout` seconds (deqp-runner's per-test timeout). Returns (stdout, rc, timed_out)."""
    e = dict(BASE_ENV)
    e.update(env or {})
    p = subprocess.Popen([CASES] + args, env=e, cwd=WORK, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    chunks, timed_out = [], False
    while True:
        ready, _, _ = select.select([p.stdout], [], [], idle_timeout)
        if not ready:
            timed_out = True
            p.kill()
            break
        data = os.read(p.stdout.fileno(), 65536)
        if not data:
            break
        chunks.append(data)
    rc = p.wait()
    rest = p.stdout.read()
    if rest:
        chunks.append(rest)
    return b"".join(chunks).decode(errors="replace"), rc, timed_out


def deqp_runner(tests, args, env, group_size, idle_timeout):
    """deqp-runner's loop: groups of tests, each run as one process with
    --gtest_filter=A:B:C; when the process crashes or hangs, the test it was in is recorded
    (crash, timeout) and the rest of the group runs again in a fresh process."""
    status, launches = {}, 0
    for g in range(0, len(tests), group_size):
        remaining = tests[g:g + group_size]
        while remaining:
            launches += 1
            out, rc, timed_out = run_watched(["--gtest_filter=" + ":".join(remaining)] + args, env, idle_timeout)
            got = results_of(out)
            current = [n for n, s in got.items() if s == "running"]
            for n, s in got.items():
                if s != "running":
                    status[n] = s
            if timed_out or rc not in (0, 1):
                # The test in progress is the culprit; with none in progress, the rest is lost.
                if current:
                    status[current[0]] = "timeout" if timed_out else "crash"
                else:
                    for n in remaining:
                        status.setdefault(n, "missing")
            else:
                for n in remaining:
                    status.setdefault(n, "missing")
            remaining = [n for n in remaining if n not in status]
    return status, launches


WORK = tempfile.mkdtemp(prefix="glparity-runners-")
REF = ["--glp-backends=reference-float"]


def mode_gtest():
    # Every case x default evaluator, each name once, each readable by deqp-runner.
    cases = [l.split()[0] for l in subprocess.run([GLPARITY, "list"], capture_output=True, text=True).stdout.splitlines() if l.strip()]
    names = listed([])
    check(len(cases) > 100, "glparity list gives the case tree (%d cases)" % len(cases))
    check(len(names) == 3 * len(cases), "--gtest_list_tests: %d tests for %d cases x 3 default evaluators" % (len(names), len(cases)))
    check(len(set(names)) == len(names), "every listed name is unique")
    # The default evaluators (tools/sweep/sweep_backends.hpp kDefaultSweepBackends), by the names' ends.
    ends = {n.rsplit("__", 1)[1] for n in names}
    check(ends == {"ffOsmesaLlvmpipe", "ffOsmesaSoftpipe", "glslVertexLlvmpipe"}, "the default evaluators: %s" % sorted(ends))
    check(all(re.fullmatch(r"[A-Za-z0-9_]+\.[A-Za-z0-9_]+", n) for n in names), "names hold [A-Za-z0-9_] and one '.'")
    t0 = time.time()
    run(["--gtest_list_tests"])
    print("listing %d tests: %.2f s" % (len(names), time.time() - t0))

    # --gtest_filter picks exactly the one named.
    ref = listed(REF)
    one = ref[len(ref) // 2]
    p = run(["--gtest_filter=" + one] + REF)
    ran = results_of(p.stdout)
    check(p.returncode == 0 and list(ran) == [one] and ran[one] == "pass",
          "--gtest_filter=%s runs it alone (%s)" % (one, ran))
    # A negative filter and a wildcard, as gtest reads them.
    suite = one.split(".")[0]
    in_suite = [n for n in ref if n.startswith(suite + ".")]
    p = run(["--gtest_filter=" + suite + ".*-" + one] + REF)
    check(sorted(results_of(p.stdout)) == sorted(set(in_suite) - {one}), "--gtest_filter=%s.*-%s" % (suite, one))

    subset = "--glp-include=lighting.spot.*,lighting.attenuation.*"
    sel = listed(REF + [subset])
    check(len(sel) > 10, "a subset to run (%d tests)" % len(sel))
    # --gtest_repeat, --gtest_shuffle, --gtest_brief.
    p = run(["--gtest_repeat=2"] + REF + [subset])
    check(p.stdout.count("[ RUN      ]") == 2 * len(sel), "--gtest_repeat=2 runs each test twice")
    p = run(["--gtest_shuffle", "--gtest_random_seed=7"] + REF + [subset])
    order = [RUN_RE.match(l).group(1) for l in p.stdout.splitlines() if RUN_RE.match(l)]
    check(sorted(order) == sorted(sel) and order != sel and "Randomizing tests' orders" in p.stdout,
          "--gtest_shuffle runs the same tests in another order")
    p = run(["--gtest_brief=1"] + REF + [subset])
    check(p.returncode == 0 and "[ RUN      ]" not in p.stdout and ("%d tests" % len(sel)) in p.stdout,
          "--gtest_brief=1 prints the summary only")

    # --gtest_output=xml: and json: write what gtest writes.
    xml_path, json_path = os.path.join(WORK, "out.xml"), os.path.join(WORK, "out.json")
    p = run(["--gtest_output=xml:" + xml_path] + REF + [subset])
    root = ET.parse(xml_path).getroot()
    cases_xml = root.findall(".//testcase")
    check(root.tag == "testsuites" and int(root.get("tests")) == len(sel) and len(cases_xml) == len(sel),
          "XML: %s tests" % root.get("tests"))
    props = {pr.get("name"): pr.get("value") for pr in cases_xml[0].iter("property")}
    check(props.get("evaluator") == "reference-float" and props.get("case", "").startswith("lighting."),
          "XML: each testcase names its case and evaluator (%s)" % props)
    p = run(["--gtest_output=json:" + json_path] + REF + [subset])
    doc = json.load(open(json_path))
    check(doc.get("tests") == len(sel) and sum(len(s["testsuite"]) for s in doc["testsuites"]) == len(sel),
          "JSON: %s tests" % doc.get("tests"))

    # Its own flags, and bad input as exit 2 naming the flag or variable.
    p = run(["--glp-help"])
    check(p.returncode == 0 and "--glp-backends" in p.stdout, "--glp-help")
    p = run(["--glp-backend=reference-float"])
    check(p.returncode == 2 and "did you mean --glp-backends" in p.stderr, "a mistyped flag: exit 2 (%s)" % p.stderr.strip())
    p = run(["--gtest_list_tests"], {"GLP_CASES_RANDOM": "lots"})
    check(p.returncode == 2 and "GLP_CASES_RANDOM" in p.stderr, "a bad variable: exit 2 (%s)" % p.stderr.strip())
    p = run(["--gtest_list_tests"], {"CI_NODE_INDEX": "0", "CI_NODE_TOTAL": "2"})
    check(p.returncode == 2 and "CI_NODE_INDEX" in p.stderr, "a bad CI variable: exit 2 (%s)" % p.stderr.strip())
    p = run(["--gtest_list_tests", "--glp-include=nothing.*"])
    check(p.returncode == 2, "a glob that selects nothing: exit 2 (%s)" % p.stderr.strip())
    # The flag over the variable.
    check(listed(["--glp-backends=reference-float"], {"GLP_CASES_BACKENDS": "ff-*"}) == ref, "--glp-backends over GLP_CASES_BACKENDS")
    check(listed([], {"GLP_CASES_BACKENDS": "reference-float"}) == ref, "GLP_CASES_BACKENDS alone")


def mode_deqp():
    args = REF + ["--glp-include=lighting.*"]
    tests = listed(args)
    check(len(tests) >= 40, "%d tests to run in groups" % len(tests))
    # The plain run: every test in one process.
    plain = results_of(run(args).stdout)
    check(sorted(plain) == sorted(tests), "one process runs every listed test")
    group = 10
    crash, hang = tests[2], tests[group + 5]  # the middle of the first and the second group
    env = {"GLP_CASES_PLANT_CRASH": crash, "GLP_CASES_PLANT_HANG": hang}
    t0 = time.time()
    status, launches = deqp_runner(tests, args, env, group, idle_timeout=10)
    print("deqp-runner style: %d tests in groups of %d, %d processes, %.1f s" % (len(tests), group, launches, time.time() - t0))
    check(sorted(status) == sorted(tests), "every test is accounted for (%d of %d)" % (len(status), len(tests)))
    check(status.get(crash) == "crash", "the planted crash is recorded for %s (%s)" % (crash, status.get(crash)))
    check(status.get(hang) == "timeout", "the planted hang is recorded for %s (%s)" % (hang, status.get(hang)))
    check("missing" not in status.values(), "no test lost")
    others = {n: s for n, s in status.items() if n not in (crash, hang)}
    check(all(plain[n] == s for n, s in others.items()), "the other tests as in the plain run")
    groups_hit = 2
    check(launches == (len(tests) + group - 1) // group + groups_hit, "each fault reran the rest of its group once (%d processes)" % launches)


def mode_parallel():
    args = REF + ["--glp-include=lighting.*,pairwise.00*"]
    tests = listed(args)
    check(len(tests) > 30, "%d tests" % len(tests))
    # gtest-parallel: one process per test, several at once.
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        outs = list(pool.map(lambda n: (n, run(["--gtest_filter=" + n] + args)), tests[:16]))
    for n, p in outs:
        ran = results_of(p.stdout)
        check(p.returncode == 0 and list(ran) == [n], "gtest-parallel style: %s alone in its process (%s)" % (n, ran))
    # Shards side by side, from each source: disjoint, and together every test.
    n = 3
    sources = {
        "gtest": [{"GTEST_TOTAL_SHARDS": str(n), "GTEST_SHARD_INDEX": str(i)} for i in range(n)],
        "gitlab": [{"CI_NODE_TOTAL": str(n), "CI_NODE_INDEX": str(i + 1)} for i in range(n)],
        "kubernetes": [{"JOB_COMPLETION_INDEX": str(i), "GLP_SHARD_COUNT": str(n)} for i in range(n)],
        "flag": [{} for i in range(n)],
    }
    for source, envs in sources.items():
        extra = lambda i: (["--glp-shard=%d/%d" % (i, n)] if source == "flag" else [])
        status_files = []
        if source == "gtest":
            for i, e in enumerate(envs):
                e["GTEST_SHARD_STATUS_FILE"] = os.path.join(WORK, "status%d" % i)
                status_files.append(e["GTEST_SHARD_STATUS_FILE"])
        with concurrent.futures.ThreadPoolExecutor(max_workers=n) as pool:
            runs = list(pool.map(lambda i: run(args + extra(i), envs[i]), range(n)))
        sets = [set(results_of(p.stdout)) for p in runs]
        check(all(p.returncode == 0 for p in runs), "%s: every shard exits 0" % source)
        union = set().union(*sets)
        check(union == set(tests), "%s: the shards together run every test (%d of %d)" % (source, len(union), len(tests)))
        check(sum(len(s) for s in sets) == len(tests), "%s: no test in two shards" % source)
        check(all(len(s) > 0 for s in sets), "%s: no shard empty" % source)
        # gtest lists every test whatever its shard (as every gtest binary does); the other
        # sources filter the registration, so a shard lists what it runs.
        for i in range(n):
            want = set(tests) if source == "gtest" else sets[i]
            check(set(listed(args + extra(i), envs[i])) == want, "%s: shard %d lists %s" % (
                source, i, "every test" if source == "gtest" else "what it runs"))
        for f in status_files:
            check(os.path.exists(f), "GTEST_SHARD_STATUS_FILE is touched (%s)" % f)


def gl_available():
    p = subprocess.run([GLPARITY, "backends", "--backends", "glsl-vertex-llvmpipe,ff-osmesa-llvmpipe"], capture_output=True, text=True)
    return p.returncode == 0, p.stdout + p.stderr


def mode_failures():
    ok, why = gl_available()
    if not ok:
        if os.environ.get("GLP_REQUIRE_GL"):
            check(False, "GLP_REQUIRE_GL is set but the GL evaluators cannot run: " + why)
            return
        print("skipped: the GL evaluators cannot run here: " + why)
        sys.exit(77)
    bug = "glsl-vertex-llvmpipe+bug-attenuation-off-ambient"
    hang = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "user_glsl", "hang.vert")
    args = ["--glp-backends=%s,ff-osmesa-llvmpipe,user-glsl:hang" % bug, "--glp-user-glsl=" + hang, "--glp-timeout=3",
            "--glp-include=lighting.attenuation.constant,corpus.default.phong-23,corpus.shininess_0_attenuated_spot",
            "--glp-out=" + os.path.join(WORK, "o")]
    xml_path, json_path = os.path.join(WORK, "f.xml"), os.path.join(WORK, "f.json")
    p = run(["--gtest_output=xml:" + xml_path] + args, timeout=600)
    check(p.returncode == 1, "failures: exit 1 (%d)" % p.returncode)
    got = results_of(p.stdout)
    check(len(got) == 9, "3 cases x 3 evaluators ran (%d)" % len(got))
    fail = "Lighting_Attenuation.constant__glslVertexLlvmpipeZZ2BbugAttenuationOffAmbient"
    dev = "Corpus.shininess_0_attenuated_spot__ffOsmesaLlvmpipe"
    na = "Corpus_Default.phongZ23__ffOsmesaLlvmpipe"
    timed = "Lighting_Attenuation.constant__userGlslZZ3Ahang"
    check(got.get(fail) == "fail", "the planted bug fails (%s)" % got.get(fail))
    check(got.get(dev) == "fail", "a known deviation fails without --glp-allow-known-deviations (%s)" % got.get(dev))
    check(got.get(na) == "skip", "n/a is a skip (%s)" % got.get(na))
    check(got.get(timed) == "fail", "an evaluator's hang is a failing test, in its own child process (%s)" % got.get(timed))
    check("n/a: " in p.stdout, "the skip says why")
    root = ET.parse(xml_path).getroot()
    by_name = {tc.get("classname") + "." + tc.get("name"): tc for tc in root.iter("testcase")}
    msg = by_name[fail].find("failure").get("message")
    for part in ("light0.ambient: max |err|", "> tolerance", "worst pixel (", "reproducer: ", "replay:     glparity run "):
        check(part in msg, "the failure's message holds %r" % part)
    check("timeout" in by_name[timed].find("failure").get("message"), "the hang's message says timeout")
    check("mesa-ff-shininess0-lit-exponent" in by_name[dev].find("failure").get("message"), "the deviation is named")
    check(by_name[na].find("skipped") is not None, "XML: n/a is <skipped>")
    props = {pr.get("name"): pr.get("value") for pr in by_name[fail].iter("property")}
    repro = props.get("reproducer", "")
    check(os.path.isfile(repro), "the reproducer is written (%s)" % repro)
    # The replay command fails the same way in glparity itself.
    replay = props.get("replay", "")
    check(replay.startswith("glparity run "), "the replay command (%s)" % replay)
    r = subprocess.run([GLPARITY] + replay.split()[1:], capture_output=True, text=True, cwd=WORK)
    check(r.returncode == 1 and "light0.ambient" in r.stdout, "the replay fails in glparity (%d)" % r.returncode)
    p = run(["--gtest_output=json:" + json_path, "--glp-allow-known-deviations"] + args, timeout=600)
    doc = json.load(open(json_path))
    results = {t["classname"] + "." + t["name"]: t for s in doc["testsuites"] for t in s["testsuite"]}
    check(len(results) == 9, "JSON: 9 tests")
    check("failures" in results[fail] and "failures" not in results[dev], "JSON: with --glp-allow-known-deviations the deviation passes")
    check(results[na].get("result") == "SKIPPED", "JSON: n/a is SKIPPED (%s)" % results[na].get("result"))


{"gtest": mode_gtest, "deqp": mode_deqp, "parallel": mode_parallel, "failures": mode_failures}[MODE]()
if FAILURES:
    print("%d check(s) failed" % len(FAILURES))
    sys.exit(1)
print("ok: " + MODE)
