"""pip install ./examples/python: builds the `feeler` extension over the header-only library in ../../include.

Debian 12 (PEP 668): python3 -m venv --system-site-packages VENV && VENV/bin/pip install --no-build-isolation .
"""
import importlib.util
import os
import shutil
import subprocess
import sys


def require_build_modules():
    """pybind11 (to build) and numpy (to run) must be importable by the Python pip runs this with. With
    --no-build-isolation that is the venv's own: a venv of Debian's python3 made with --system-site-packages sees
    Debian's python3-pybind11 and python3-numpy; a venv of another interpreter (pyenv, conda, a python.org build)
    does not, whatever apt installed. Say so before anything is compiled, naming both ways out."""
    missing = [name for name in ("pybind11", "numpy") if importlib.util.find_spec(name) is None]
    if not missing:
        return
    venv = sys.prefix if sys.prefix != sys.base_prefix else "VENV"
    sys.exit(
        "feeler: cannot build: " + " and ".join(missing) + (" is" if len(missing) == 1 else " are") +
        " not importable by " + sys.executable + " (Python " + sys.version.split()[0] + ", base " + sys.base_prefix +
        "). Either\n"
        "  1. create the venv from Debian's python3, which sees Debian's packages:\n"
        "       sudo apt-get install python3-dev python3-numpy python3-pybind11 pybind11-dev python3-setuptools "
        "python3-venv\n"
        "       /usr/bin/python3 -m venv --system-site-packages VENV\n"
        "       VENV/bin/pip install --no-build-isolation ./examples/python\n"
        "  2. or install pybind11 and numpy into this venv (needs the network or a wheel cache):\n"
        "       " + venv + "/bin/pip install pybind11 numpy\n"
        "     and run the same pip install --no-build-isolation again.")


require_build_modules()

from pybind11.setup_helpers import ParallelCompile, Pybind11Extension, build_ext  # noqa: E402
from setuptools import setup  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
INCLUDE = os.path.normpath(os.path.join(HERE, "..", "..", "include"))


def version():
    with open(os.path.join(INCLUDE, "feeler", "version.hpp")) as f:
        for line in f:
            if line.startswith("#define FEELER_VERSION_STRING"):
                return line.split('"')[1]
    raise RuntimeError("FEELER_VERSION_STRING not found in " + INCLUDE)


def eigen_include():
    """Eigen's headers: pkg-config eigen3 when it answers, else Debian's /usr/include/eigen3."""
    if shutil.which("pkg-config"):
        out = subprocess.run(["pkg-config", "--cflags-only-I", "eigen3"], capture_output=True, text=True)
        if out.returncode == 0 and out.stdout.strip():
            return [flag[2:] for flag in out.stdout.split() if flag.startswith("-I")]
    for candidate in ("/usr/include/eigen3", "/usr/local/include/eigen3"):
        if os.path.isfile(os.path.join(candidate, "Eigen", "Core")):
            return [candidate]
    raise RuntimeError("Eigen 3 not found: install libeigen3-dev (or set PKG_CONFIG_PATH)")


if not os.path.isfile(os.path.join(INCLUDE, "feeler", "feeler.hpp")):
    raise RuntimeError("the feeler headers are not at " + INCLUDE + ": install from a checkout of the repository")

# One translation unit per component, compiled in parallel (NPY_NUM_BUILD_JOBS overrides the job count).
ParallelCompile("NPY_NUM_BUILD_JOBS", default=os.cpu_count() or 1).install()
SOURCES = ["module", "cloud", "descriptor", "memory", "planner", "sim", "agent", "merge"]
extension = Pybind11Extension(
    "feeler",
    [os.path.join("src", name + ".cpp") for name in SOURCES],
    include_dirs=[INCLUDE] + eigen_include(),
    cxx_std=20,
    extra_compile_args=["-O2"],
)

# Always recompile: setuptools compares only the .cpp files' times, not the library headers they include, so
# an install after a header change would otherwise reuse stale objects. FEELER_BUILD_BASE moves the build's
# scratch files out of the source tree (the ctest sets it).
options = {"build_ext": {"force": True}}
if os.environ.get("FEELER_BUILD_BASE"):
    options["build"] = {"build_base": os.environ["FEELER_BUILD_BASE"]}
    options["egg_info"] = {"egg_base": os.environ["FEELER_BUILD_BASE"]}

setup(
    name="feeler",
    version=version(),
    description="Self-supervised traversability from haptic cues: Python bindings of the feeler C++ library",
    ext_modules=[extension],
    cmdclass={"build_ext": build_ext},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
    options=options,
)
