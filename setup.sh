#!/usr/bin/env bash
# touchtrack set-up on Debian 12, as root (or with sudo). Idempotent, and quick when
# nothing changed: it installs only missing packages and rebuilds only what changed.
#
#   ./setup.sh          install what is missing, build Release, run the main job (touchtrack demo)
#   ./setup.sh test     install what is missing, build, run the test suite
#   ./setup.sh build    install what is missing and build, nothing else
set -euo pipefail
cd "$(dirname "$0")"

mode=${1:-demo}
case "$mode" in
  demo|test|build) ;;
  *) echo "setup.sh: '$mode' is not a mode; expected demo (default), test or build" >&2; exit 2 ;;
esac

# Debian packages touchtrack builds with (see docs/architecture.md, "Dependencies").
packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libnanoflann-dev libopencv-dev libassimp-dev nlohmann-json3-dev libcli11-dev
  zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev
  liblo-dev liblo-tools libopenni2-dev libfreenect-dev
  libcpp-httplib-dev chromium clang libclang-rt-14-dev
)
# The web viewer's page is built from npm packages (web/package-lock.json) with Node.js.
command -v npm >/dev/null || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup.sh: missing packages (${missing[*]}) and not root; run as root" >&2; exit 1; }
    sudo_cmd=(sudo)
  fi
  echo "setup.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# three.js for the page and playwright-core for its browser test, as locked; again only
# when the lock file changed.
if [ ! -f web/node_modules/.package-lock.json ] || [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
  echo "setup.sh: installing the web viewer's npm packages (web/package-lock.json)"
  (cd web && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi

jobs=$(nproc)
log=build/setup-build.log
mkdir -p build
if ! { cmake --preset release && cmake --build --preset release -j "$jobs"; } >"$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "setup.sh: the build failed; the whole log is $log" >&2
  exit 1
fi

case "$mode" in
  demo)
    ./build/release/apps/touchtrack/touchtrack demo
    ;;
  test)
    ctest --preset release -j "$jobs"
    ;;
  build) ;;
esac
