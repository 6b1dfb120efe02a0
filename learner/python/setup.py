"""Installs the built package (CMake builds it first, into build/python/copo_sdp):

    cmake --build build -j2
    /usr/bin/python3 -m pip install --no-build-isolation --user --break-system-packages learner/python

COPO_BUILD_DIR names another build directory. Debian's setuptools only; nothing is downloaded.
"""
import os
import pathlib

from setuptools import setup

here = pathlib.Path(__file__).resolve().parent
build = pathlib.Path(os.environ.get("COPO_BUILD_DIR", here.parents[1] / "build")).resolve()
package = build / "python" / "copo_sdp"
if not any(package.glob("_core*.so")):
    raise SystemExit(f"no built module in {package}: run cmake --build first (or set COPO_BUILD_DIR)")

setup(
    name="copo_sdp",
    version="0.1.0",
    description="Self-driven particle scenes, vectorised, and trained CoPO populations (C++ core)",
    packages=["copo_sdp"],
    package_dir={"copo_sdp": os.path.relpath(package, here)},
    package_data={"copo_sdp": ["_core*.so"]},
    python_requires=">=3.9",
    install_requires=["numpy"],
)
