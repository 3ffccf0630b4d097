#!/usr/bin/env python3
"""The CI recipes of docs/ci/ run as they are written (docs/ci-recipes.md).

  check_recipes.py BUILD_DIR

Each recipe is parsed as YAML, its structure checked (GitLab `parallel:`, a GitHub
Actions matrix, a Kubernetes Indexed Job, and in each a merge that compares with a
baseline), and then its shell commands are run here as the CI system would run them:
every shard side by side with the variables that system sets (GitLab's CI_NODE_INDEX /
CI_NODE_TOTAL, the matrix value GitHub substitutes, Kubernetes' JOB_COMPLETION_INDEX),
then the merge. Only the size of the sweep is made smaller (`--random 300` becomes
`--random 8 --no-corpus --include lighting.spot.*,random.*`), so that the test takes
seconds. The baseline the merge compares with is the failures file of the same sweep
run unsharded: the merge must then pass (exit 0), its failures file must equal the
baseline, and its sweep.json must hold every case once.

Exit status: 0 every recipe ran, 1 a check failed (each printed), 77 no GL context here
(skipped; with GLP_REQUIRE_GL=1 a failure instead).
"""
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import gl_probe  # noqa: E402  (tests/gl_probe.py)
RECIPES = os.path.join(ROOT, "docs", "ci")
SMALL = "--random 8 --no-corpus --include lighting.spot.*,random.*"
failures = []


def fail(what):
    failures.append(what)
    print("FAIL: " + what)


def smaller(command):
    if "--random 300" not in command and "glparity sweep" in command:
        fail("a sweep command without --random 300 to make smaller: " + command)
    return command.replace("--random 300", SMALL)


def run_side_by_side(commands, cwd, path):
    """[(command, extra env)] at once, as parallel jobs; returns [(rc, output)]."""
    procs = []
    for cmd, env in commands:
        e = dict(os.environ, PATH=path + os.pathsep + os.environ["PATH"], **env)
        procs.append(subprocess.Popen(["/bin/sh", "-c", cmd], cwd=cwd, env=e, stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, text=True))
    return [(p.wait(), p.stdout.read()) for p in procs]


def check_merged(name, work, merged, baseline_text):
    with open(os.path.join(merged, "sweep.json")) as f:
        doc = json.load(f)
    names = [c["name"] for c in doc["cases"]]
    if len(names) != len(set(names)) or len(names) != doc["selection"]["selected_cases"]:
        fail("%s: the merged sweep holds %d cases (%d distinct) of %d selected" %
             (name, len(names), len(set(names)), doc["selection"]["selected_cases"]))
    if len(doc.get("merged_from", [])) != 4:
        fail("%s: merged from %d shards, not 4" % (name, len(doc.get("merged_from", []))))
    merged_failures = os.path.join(merged, "failures.txt")
    with open(os.path.join(work, "unsharded", "failures.txt")) as f:
        want = f.read()
    with open(merged_failures) as f:
        got = f.read()
    if got != want:
        fail("%s: the merged failures file differs from the unsharded sweep's:\n%s\n---\n%s" % (name, got, want))
    junit = os.path.join(merged, "junit.xml")
    if not os.path.exists(junit):
        fail("%s: no merged JUnit at %s" % (name, junit))


def main():
    build = os.path.abspath(sys.argv[1])
    exe = os.path.join(build, "glparity")
    status = gl_probe.without_gl(build, "ci recipes")
    if status is not None:
        return status

    with open(os.path.join(RECIPES, "gitlab-ci.yml")) as f:
        gitlab = yaml.safe_load(f)
    with open(os.path.join(RECIPES, "github-actions.yml")) as f:
        github = yaml.safe_load(f)
    with open(os.path.join(RECIPES, "kubernetes-job.yml")) as f:
        k8s = list(yaml.safe_load_all(f))

    with tempfile.TemporaryDirectory(prefix="glparity-ci-") as tmp:
        bindir = os.path.join(tmp, "bin")
        os.makedirs(bindir)
        os.symlink(exe, os.path.join(bindir, "glparity"))

        def workdir(name, seed):
            """A checkout-like folder: build/glparity, and the baseline at ci/glparity-failures.csv:
            the failures of the same sweep run unsharded."""
            w = os.path.join(tmp, name)
            os.makedirs(os.path.join(w, "ci"))
            os.makedirs(os.path.join(w, "build"))
            os.symlink(exe, os.path.join(w, "build", "glparity"))
            # The unsharded sweep, and its failures in deqp-runner's form (a merge of its one shard).
            r = subprocess.run(["/bin/sh", "-c", "glparity sweep " + SMALL + " --seed %s --jobs 2 --out unsharded "
                                "--allow-known-deviations -q; test $? -le 1 && glparity merge unsharded --out one "
                                "--failures ci/glparity-failures.csv -q" % seed],
                               cwd=w, env=dict(os.environ, PATH=bindir + os.pathsep + os.environ["PATH"]),
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if r.returncode not in (0, 1):
                fail("%s: the unsharded sweep exited %d:\n%s" % (name, r.returncode, r.stdout))
            with open(os.path.join(w, "ci", "glparity-failures.csv")) as f:
                return w, f.read()

        # --- GitLab: parallel: 4, CI_NODE_INDEX 1..4 -------------------------------
        job = gitlab["glparity-sweep"]
        merge = gitlab["glparity-merge"]
        n = job.get("parallel")
        if n != 4:
            fail("gitlab: glparity-sweep has parallel: %r, not 4" % n)
        if merge.get("needs") != ["glparity-sweep"]:
            fail("gitlab: glparity-merge does not need glparity-sweep")
        if "merged/junit.xml" != merge.get("artifacts", {}).get("reports", {}).get("junit"):
            fail("gitlab: the merged JUnit is not the pipeline's junit report")
        pipeline = "7"
        w, baseline = workdir("gitlab", pipeline)
        sweep_var = gitlab["variables"]["GLP_SWEEP"]
        env = {"GLP_SWEEP": smaller(sweep_var).replace("$CI_PIPELINE_ID", pipeline), "CI_PIPELINE_ID": pipeline}
        cmds = []
        for i in range(1, 5):
            for line in job["script"]:
                cmds.append((line, dict(env, CI_NODE_INDEX=str(i), CI_NODE_TOTAL="4")))
        for k, (rc, out) in enumerate(run_side_by_side(cmds, w, bindir)):
            if rc != 0:
                fail("gitlab: shard %d exited %d:\n%s" % (k + 1, rc, out[-1500:]))
            if "from CI_NODE_INDEX/CI_NODE_TOTAL" not in out.splitlines()[0]:
                fail("gitlab: shard %d does not say where its shard came from: %s" % (k + 1, out.splitlines()[0]))
        for line in merge["script"]:
            (rc, out), = run_side_by_side([(line, env)], w, bindir)
            if rc != 0:
                fail("gitlab: the merge exited %d:\n%s" % (rc, out[-2000:]))
        check_merged("gitlab", w, os.path.join(w, "merged"), baseline)

        # --- GitHub Actions: a matrix of 4 shards, then merge -----------------------
        sweep = github["jobs"]["sweep"]
        shards = sweep["strategy"]["matrix"]["shard"]
        if shards != [0, 1, 2, 3]:
            fail("github: the matrix is %r, not shards 0..3" % shards)
        if github["jobs"]["merge"].get("needs") != "sweep":
            fail("github: merge does not need sweep")
        run_id = "11"
        w, baseline = workdir("github", run_id)
        steps = [s["run"] for s in sweep["steps"] if "run" in s and "glparity sweep" in s["run"]]
        if len(steps) != 1:
            fail("github: %d sweep steps, not 1" % len(steps))
        cmds = []
        for shard in shards:
            cmd = smaller(steps[0]).replace("${{ github.run_id }}", run_id).replace("${{ matrix.shard }}", str(shard))
            cmds.append((cmd, {}))
        for k, (rc, out) in enumerate(run_side_by_side(cmds, w, bindir)):
            if rc != 0:
                fail("github: shard %d exited %d:\n%s" % (k, rc, out[-1500:]))
        merges = [s["run"] for s in github["jobs"]["merge"]["steps"] if "run" in s and "glparity merge" in s["run"]]
        if len(merges) != 1:
            fail("github: %d merge steps, not 1" % len(merges))
        (rc, out), = run_side_by_side([(merges[0], {})], w, bindir)
        if rc != 0:
            fail("github: the merge exited %d:\n%s" % (rc, out[-2000:]))
        check_merged("github", w, os.path.join(w, "merged"), baseline)

        # --- Kubernetes: an Indexed Job of 4 completions, then the merge Job ---------
        sweep_job, merge_job = k8s
        spec = sweep_job["spec"]
        if spec.get("completionMode") != "Indexed" or spec.get("completions") != 4:
            fail("kubernetes: the sweep is not an Indexed Job of 4 completions: %r" % spec)
        c = spec["template"]["spec"]["containers"][0]
        cenv = {e["name"]: e["value"] for e in c.get("env", [])}
        if cenv.get("GLP_SHARD_COUNT") != str(spec["completions"]):
            fail("kubernetes: GLP_SHARD_COUNT %r is not the completions %r" % (cenv.get("GLP_SHARD_COUNT"), spec["completions"]))
        w, baseline = workdir("kubernetes", cenv.get("GLP_SEED", "0"))
        results = os.path.join(w, "results")
        os.makedirs(results)
        os.makedirs(os.path.join(w, "baseline"))
        shutil.copy(os.path.join(w, "ci", "glparity-failures.csv"), os.path.join(w, "baseline", "glparity-failures.csv"))
        local = lambda s: s.replace("/results", results).replace("/baseline", os.path.join(w, "baseline"))
        cmds = [(local(smaller(c["args"][0])), dict(cenv, JOB_COMPLETION_INDEX=str(i))) for i in range(4)]
        for k, (rc, out) in enumerate(run_side_by_side(cmds, w, bindir)):
            if rc != 0:
                fail("kubernetes: completion %d exited %d:\n%s" % (k, rc, out[-1500:]))
            if "JOB_COMPLETION_INDEX" not in out.splitlines()[0]:
                fail("kubernetes: completion %d does not say where its shard came from: %s" % (k, out.splitlines()[0]))
        m = merge_job["spec"]["template"]["spec"]["containers"][0]
        (rc, out), = run_side_by_side([(local(m["args"][0]), {})], w, bindir)
        if rc != 0:
            fail("kubernetes: the merge exited %d:\n%s" % (rc, out[-2000:]))
        check_merged("kubernetes", w, os.path.join(results, "merged"), baseline)

    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("the GitLab, GitHub Actions and Kubernetes recipes ran as written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
