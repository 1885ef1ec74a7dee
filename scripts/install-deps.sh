#!/usr/bin/env bash
# Installs visforce's dependencies from Debian's packages, by group (docs/building.md says which
# make target needs which):
#   scripts/install-deps.sh [GROUP...]         the groups' packages (no GROUP: all of them)
#   scripts/install-deps.sh --list [GROUP...]  prints them, one a line, and installs nothing
#   scripts/install-deps.sh --check            checks that every package is in exactly one group
# Idempotent: installs only what is missing; uses sudo when not root.
set -euo pipefail

groups=(build reproduce test browser sanitize fuzz slurm docs bench)

# build: the default configuration (every layer, the Python package) and the tools the CLI runs.
build=(
  build-essential cmake
  ninja-build            # the generator of the build folders the Makefile configures
  libeigen3-dev          # Eigen 3.4: fixed-size linear algebra
  libboost-dev           # Boost.Odeint (header-only)
  libyaml-cpp-dev        # scenario files
  libcli11-dev           # command line
  nlohmann-json3-dev     # summary.json
  libtbb-dev             # oneTBB: parallel worst-case search and sweeps
  libnlopt-cxx-dev       # NLopt: gain tuning
  liborocos-kdl-dev      # KDL: the robot layer's dynamics and kinematics of serial arms (VISFORCE_WITH_URDF)
  liburdfdom-dev         # urdfdom: the robot layer's URDF reader (without ROS: the conversion to KDL is ours); the Panda model's test
  gnuplot-nox            # visforce plot: the figures (pngcairo, svg, gif terminals)
  fonts-dejavu-core      # the figures' font
  libmujoco-dev          # MuJoCo 2.2.2: the second plant (simulation.plant: mujoco; VISFORCE_WITH_MUJOCO)
  libqhull-dev           # needed by MuJoCo's CMake configuration
  libegl-dev libegl-mesa0  # the rendered camera: a headless GL context on Mesa's EGL (surfaceless; VISFORCE_WITH_VISION)
  libosmesa6-dev         # ... or on OSMesa (VISFORCE_GL=osmesa)
  libgl-dev              # the GL headers MuJoCo's renderer and the context need
  libopencv-imgproc-dev libopencv-calib3d-dev  # the detector: threshold, components, moments, undistortPoints
  ffmpeg                 # visforce run with a rendered camera: camera.mp4 (H.264) and camera.gif
  pybind11-dev python3-dev python3-numpy  # the Python package (python/; VISFORCE_WITH_PYTHON): the extension and its arrays
  libcpp-httplib-dev     # visforce view: the local web server (VISFORCE_WITH_VIEW)
  libjs-three libjs-dygraphs  # visforce view: the page's arm (three.js) and plots (dygraphs), installed beside it
)
# reproduce: make reproduce runs the visforce command alone, whose tools are build's; nothing more.
reproduce=()
# test: make test, beyond build.
test=(
  libgtest-dev libgmock-dev  # tests
  pkg-config             # tests: the installed visforce.pc checked (tests/install/)
  python3                # tests: the layers' dependencies checked (tests/architecture/)
  python3-pytest         # tests/python/
  dart-doc               # tests/robot/: the Barrett WAM's URDF (data/urdf/wam/wam.urdf), a model nobody here wrote
  python3-matplotlib     # examples/python/: the figures (run by tests/python/test_examples.py)
  python3-nbclient python3-nbformat python3-ipykernel python3-matplotlib-inline  # the tutorial notebook, run by tests/python (and make docs)
)
# browser: pages opened headless, by test (report.html, every image loaded; visforce view's page driven
# by tests/view/) and by docs.
browser=(
  chromium
  python3-selenium chromium-driver  # WebDriver: tests/view/ and make test-docs drive headless Chromium
)
# sanitize: make test-tsan's compiler, and the linker of make test-sanitize's and test-tsan's builds.
sanitize=(
  clang                  # make test-tsan's compiler (make test-sanitize's is GCC); fuzz's too
  lld                    # links the sanitizer, ThreadSanitizer and fuzz builds
)
# fuzz: make fuzz / fuzz-smoke, beyond build and sanitize.
fuzz=(
  libfuzzer-14-dev       # the fuzz targets of fuzz/ (libFuzzer needs clang)
)
# slurm: make test-slurm.
slurm=(
  slurm-wlm munge        # examples/slurm/ on a single-node Slurm (daemons started by the test)
)
# docs: the documentation's build (its API pages, guides and executed notebooks).
docs=(
  doxygen                # the API reference from include/
  python3-sphinx         # the site
  python3-myst-parser    # its pages in Markdown (docs/*.md)
  python3-breathe        # doxygen's XML in Sphinx
  python3-sphinx-rtd-theme  # the site's theme (Debian's furo loads its assets from /javascript/, absent offline)
  jupyter-nbconvert      # the executed notebook as a page
)
# bench: make bench.
bench=(
  libbenchmark-dev       # bench/
)

# The groups each group brings with it (whose packages stay theirs alone).
requires_build=() requires_reproduce=() requires_browser=() requires_sanitize=() requires_slurm=() requires_bench=()
requires_test=(browser)
requires_docs=(browser)
requires_fuzz=(sanitize)

die() { echo "install-deps: $*" >&2; exit 2; }

is_group() {
  local g
  for g in "${groups[@]}"; do [ "$g" = "$1" ] && return 0; done
  return 1
}

# Every package in exactly one group.
check() {
  local -A owner=()
  local g p status=0
  for g in "${groups[@]}"; do
    local -n members="$g"
    for p in "${members[@]}"; do
      if [ -n "${owner[$p]:-}" ]; then
        echo "install-deps: $p is in two groups, ${owner[$p]} and $g" >&2
        status=1
      fi
      owner[$p]="$g"
    done
    unset -n members
  done
  return "$status"
}

# The packages of the groups asked for and of the groups they bring, each once, in group order.
wanted=()
add_group() {
  local g="$1" p r
  local -n members="$g"
  local -n required="requires_$g"
  for r in "${required[@]}"; do add_group "$r"; done
  for p in "${members[@]}"; do
    [[ " ${wanted[*]} " == *" $p "* ]] || wanted+=("$p")
  done
  unset -n members required
}
list=false
case "${1:-}" in
  --check) check; exit $? ;;
  --list) list=true; shift ;;
  -*) die "unknown option $1 (options: --list, --check)" ;;
esac
check || exit 1

asked=("$@")
((${#asked[@]} > 0)) || asked=(all)
for g in "${asked[@]}"; do
  if [ "$g" = all ]; then
    for a in "${groups[@]}"; do add_group "$a"; done
  elif is_group "$g"; then
    add_group "$g"
  else
    die "unknown group '$g' (groups: ${groups[*]} all)"
  fi
done

if $list; then
  ((${#wanted[@]} == 0)) || printf '%s\n' "${wanted[@]}"
  exit 0
fi

missing=()
for p in "${wanted[@]}"; do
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
