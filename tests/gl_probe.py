"""The GL-context probe of the Python checks that need the GL evaluators
(tests/schemas/check_schemas.py, tests/ci/check_recipes.py, .ci/pinned.py).

Each runs, from the repository root, `glparity run scenes/default.json --backends B
--no-images -q`; exit status 3 (a named evaluator unavailable) means no GL context can be
made here. Then the check is skipped (exit 77, ctest's SKIP_RETURN_CODE) with the reason,
or with GLP_REQUIRE_GL=1 fails (exit 1).

    sys.path.insert(0, <the tests/ folder>)
    import gl_probe
    status = gl_probe.without_gl(build, "schemas")
    if status is not None:
        return status
"""
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def without_gl(build, label, backends="ff-osmesa-llvmpipe"):
    """None when the evaluators `backends` of BUILD/glparity render here; else the exit
    status of a check named `label` that cannot run (printed with glparity's output):
    77, or 1 with GLP_REQUIRE_GL=1."""
    probe = subprocess.run([os.path.join(build, "glparity"), "run", "scenes/default.json",
                            "--backends", backends, "--no-images", "-q"], cwd=ROOT,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if probe.returncode != 3:
        return None
    if os.environ.get("GLP_REQUIRE_GL") == "1":
        print(label + ": GLP_REQUIRE_GL=1 but no GL context:\n" + probe.stdout)
        return 1
    print(label + ": skipped: no GL context can be made here:\n" + probe.stdout)
    return 77
