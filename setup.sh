#!/usr/bin/env bash
# fingerforge set-up and the two jobs of the README's quick start:
#   bash setup.sh main   install, build, design IFM fingers for the bracket scenario
#   bash setup.sh test   install, build, run the test suite (all but the `slow` label)
# Idempotent: packages already installed are not installed again, an up-to-date build is not
# rebuilt. Needs root (or sudo) for apt-get on a fresh Debian 12 machine.
set -euo pipefail
cd "$(dirname "$0")"
job="${1:-main}"

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libode-dev libbullet-dev libbullet-extras-dev libsimbody-dev
  libfcl-dev libccd-dev libnlopt-cxx-dev liburdfdom-dev libqhull-dev
  libyaml-cpp-dev nlohmann-json3-dev libtbb-dev libcli11-dev
  libgtest-dev libbenchmark-dev libcgal-dev libopenvdb-dev libboost-iostreams-dev
  libopenmpi-dev openmpi-bin
  openscad admesh xvfb xauth librsvg2-bin time
)

# The report's browser test (tests/report) runs in Debian's chromium; Node.js and npm build the
# report's viewer. Images that ship Node.js have npm with it; elsewhere Debian's packages.
[ "$job" = test ] && packages+=(chromium)
command -v npm >/dev/null || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${packages[@]}"
fi

# The report's npm packages (three, uPlot; esbuild bundles them; playwright-core drives the
# browser test), exactly as package-lock.json pins them; again only when the lock file changed.
web=core/report/web
if ! cmp -s "$web/package-lock.json" "$web/node_modules/.fingerforge-lock"; then
  echo "setup: installing the report's npm packages (npm ci in $web)" >&2
  (cd "$web" && npm ci --no-audit --no-fund)
  cp "$web/package-lock.json" "$web/node_modules/.fingerforge-lock"
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# configured every time (a second of work): the report's viewer is a target only once its npm
# packages are there, and an older build tree may predate them
# FF_WERROR=ON|OFF (the environment) sets -Werror at every configure, not only the first; .ci/run sets ON
werror=()
[ -n "${FF_WERROR:-}" ] && werror=(-DFF_WERROR="$FF_WERROR")
if [ -f build/build.ninja ]; then cmake -S . -B build "${werror[@]}" >/dev/null; else cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "${werror[@]}"; fi
cmake --build build -j2

case "$job" in
  main)
    # The main job: design IFM fingers for the paper's bracket on the default engine (ODE), with
    # a budget that finishes in under 2 minutes on 2 cores (measured 2026-12-21: 64 s with the sweeps, replays and report). The fingers and the report land in
    # results/bracket-ifm/ (left.stl, right.stl, design.json, journal.jsonl, convergence.svg,
    # alignment/, replays/, report/). A killed run continues with: build/fingerforge design --resume results/bracket-ifm
    build/fingerforge validate scenarios/bracket/scenario.yaml
    # It ends by printing the path of the HTML report (results/bracket-ifm/report/index.html).
    # --objective aligned: the search keeps the design that aligns the most grasps (Q breaks ties);
    # the scenario's own objective is the paper's Q, for the reproduction (docs/quality.md).
    # --initial-step 0.3: on this design the larger first simplex aligned the most of the search
    # strategies measured side by side (tests/bench/results/strategies.json).
    build/fingerforge design scenarios/bracket/scenario.yaml --method ifm --objective aligned --initial-step 0.3 --budget 30 --grasps 50 \
      --align-every 4 -o results/bracket-ifm
    ;;
  test)
    # --no-tests=error: a build tree without tests (a configure that lost them) fails, not passes
    cd build && ctest -LE slow -j2 --output-on-failure --no-tests=error
    ;;
  *)
    echo "usage: bash setup.sh [main|test]" >&2
    exit 2
    ;;
esac
