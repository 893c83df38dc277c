"""pip install ./examples/python: builds the `feeler` extension over the header-only library in ../../include.

Debian 12 (PEP 668): python3 -m venv --system-site-packages VENV && VENV/bin/pip install --no-build-isolation .
"""
import os
import shutil
import subprocess

from pybind11.setup_helpers import ParallelCompile, Pybind11Extension, build_ext
from setuptools import setup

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
SOURCES = ["module", "cloud", "descriptor", "memory", "planner", "sim"]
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
