#!/usr/bin/env bash
# Installs what microcomp needs on Debian 12 (as root), configures and builds.
# Safe to run again: installs only missing packages and rebuilds incrementally.
#   ./setup.sh            # Release build in ./build
#   BUILD_DIR=... ./setup.sh
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libsuitesparse-dev libcgal-dev libceres-dev
  libgtest-dev libbenchmark-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libfmt-dev libsundials-dev libspectra-dev gnuplot-nox libssl-dev libsqlite3-dev
  libnlopt-cxx-dev  # microcomp design: the bounded derivative-free search
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib  # the Python module
  libopenmpi-dev openmpi-bin  # microcomp sweep across processes (mpirun)
  python3  # the hostile-input test builds its device files
  clang libclang-rt-14-dev  # the ASan + UBSan and libFuzzer test (tests/fuzz)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: needs root to install packages (run as root or with sudo)" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build_dir=${BUILD_DIR:-build}
jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build_dir" -j "$jobs"

# The Python module on the path of the interpreters it was built for: a .pth
# file naming the build tree's module folder (an editable install), so that
# `python3 -c "import microcomp"` works after the build with no other step and
# always loads the module just built. Debian's python3 first; the python3 on
# PATH as well when it is another interpreter of the same version.
module_dir=$(cd "$build_dir" && pwd)/python
if ls "$module_dir"/microcomp.*.so >/dev/null 2>&1; then
  built_for=$(sed -n 's/^Python_EXECUTABLE:[A-Z]*=//p' "$build_dir/CMakeCache.txt")
  for interpreter in "${built_for:-/usr/bin/python3}" "$(command -v python3 || true)"; do
    [ -x "$interpreter" ] || continue
    "$interpreter" - "$module_dir" "${built_for:-/usr/bin/python3}" <<'PY' || true
import os, subprocess, sys, sysconfig
module_dir, built_for = sys.argv[1], sys.argv[2]
version = subprocess.run([built_for, "-c", "import sys; print(sys.version_info[:2])"],
                         capture_output=True, text=True).stdout.strip()
if str(sys.version_info[:2]) == version:
    site = sysconfig.get_paths()["purelib"]
    os.makedirs(site, exist_ok=True)
    with open(os.path.join(site, "microcomp-build-tree.pth"), "w") as f:
        f.write(module_dir + "\n")
PY
  done
fi
