#!/usr/bin/env bash
# Installs visforce's build and test dependencies from Debian's packages.
# Idempotent: installs only what is missing; uses sudo when not root.
set -euo pipefail

packages=(
  build-essential cmake
  ninja-build            # the generator of the build folders the Makefile configures
  libeigen3-dev          # Eigen 3.4: fixed-size linear algebra
  libboost-dev           # Boost.Odeint (header-only)
  libyaml-cpp-dev        # scenario files
  libcli11-dev           # command line
  nlohmann-json3-dev     # summary.json
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev       # bench/
  libtbb-dev             # oneTBB: parallel worst-case search and sweeps
  libnlopt-cxx-dev       # NLopt: gain tuning
  gnuplot-nox            # visforce plot: the figures (pngcairo, svg, gif terminals)
  fonts-dejavu-core      # the figures' font
  chromium               # tests: report.html opened headless, every image loaded
  libmujoco-dev          # MuJoCo 2.2.2: the second plant (simulation.plant: mujoco)
  libqhull-dev           # needed by MuJoCo's CMake configuration
  pkg-config             # tests: the installed visforce.pc checked (tests/install/)
  python3                # tests: the layers' dependencies checked (tests/architecture/)
  libegl-dev libegl-mesa0  # the rendered camera: a headless GL context on Mesa's EGL (surfaceless)
  libosmesa6-dev         # ... or on OSMesa (VISFORCE_GL=osmesa)
  libgl-dev              # the GL headers MuJoCo's renderer and the context need
  libopencv-imgproc-dev libopencv-calib3d-dev  # the detector: threshold, components, moments, undistortPoints
  ffmpeg                 # visforce run with a rendered camera: camera.mp4 (H.264) and camera.gif
  pybind11-dev python3-dev python3-numpy  # the Python package (python/): the extension and its arrays
  python3-pytest         # tests/python/
  python3-matplotlib     # examples/python/: the figures (run by tests/python/test_examples.py)
  python3-nbclient python3-nbformat python3-ipykernel python3-matplotlib-inline  # the tutorial notebook, executed by tests/python and make docs
  doxygen python3-sphinx python3-myst-parser python3-breathe python3-sphinx-rtd-theme jupyter-nbconvert  # make docs: the manual
  python3-selenium chromium-driver  # make test-docs: every page of the manual opened in headless Chromium
  slurm-wlm munge        # make test-slurm: examples/slurm/ on a single-node Slurm (daemons started by the test)
  clang libfuzzer-14-dev  # make fuzz / fuzz-smoke: the fuzz targets of fuzz/ (libFuzzer needs clang);
                         # clang also compiles make test-sanitize's and make test-tsan's builds
  lld                    # ... and links them
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
