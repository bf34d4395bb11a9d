#!/bin/sh
# Compares this build's washout, kinematics and limiting with another revision's, side by side
# in one process and interleaved (the only fair figures on a machine whose speed drifts):
#
#   tests/benchmarks/compare/compare.sh [REVISION] [BUILD_DIR] [-- benchmark options]
#
# REVISION defaults to 777cb57, the straightforward implementation before issue 14; BUILD_DIR to
# build (configured and built: its libraries are this build's side). The revision's sources,
# its header-only math included, are taken with git show into a temporary directory, their
# namespaces renamed washout_base and platform_base, and compiled with the project's flags. Prints the medians of 15 repetitions
# and each figure's ratio to the revision's.
set -eu
src=$(cd "$(dirname "$0")/../../.." && pwd)
rev=${1:-777cb57}
build=$(cd "${2:-$src/build}" && pwd)
[ $# -ge 2 ] && shift 2 || shift $#
[ "${1:-}" = "--" ] && shift
tmp=$(mktemp -d /tmp/motioncue-compare.XXXXXX)
trap 'rm -rf "$tmp"' EXIT INT TERM

take() {  # take PATH_IN_REPO DEST: the revision's file, namespaces and includes renamed
  # Its own frames header first (the revision's rotation and Euler kinematics, in its namespace).
  case "$2" in
    */platform*) echo '#include "base/motioncue/platform/frames.hpp"' >"$2" ;;
    *) echo '#include "base/motioncue/washout/frames.hpp"' >"$2" ;;
  esac
  git -C "$src" show "$rev:$1" | sed \
    -e 's/namespace motioncue::washout\b/namespace motioncue::washout_base/' \
    -e 's/namespace motioncue::platform {/namespace motioncue::platform_base {\
using platform::Geometry; using platform::Lengths; using platform::kNumActuators;/' \
    -e 's|}  // namespace motioncue::platform$|}  // namespace motioncue::platform_base|' \
    -e 's|"motioncue/washout/|"base/motioncue/washout/|' \
    -e 's|"motioncue/platform/kinematics.hpp"|"base/motioncue/platform/kinematics.hpp"|' \
    -e 's|"motioncue/platform/actuator_limiter.hpp"|"base/motioncue/platform/actuator_limiter.hpp"|' \
    >>"$2"
}

mkdir -p "$tmp/base/motioncue/washout" "$tmp/base/motioncue/platform" "$tmp/src"
for ns in washout platform; do  # math is header-only: a copy in each side's namespace
  git -C "$src" show "$rev:common/math/include/motioncue/math/frames.hpp" |
    sed "s/^namespace motioncue {/namespace motioncue::${ns}_base {/" \
      >"$tmp/base/motioncue/$ns/frames.hpp"
done
for h in $(git -C "$src" ls-tree --name-only "$rev" common/washout/include/motioncue/washout/); do
  take "$h" "$tmp/base/motioncue/washout/$(basename "$h")"
done
for f in $(git -C "$src" ls-tree --name-only "$rev" common/washout/src/); do
  take "$f" "$tmp/src/washout_$(basename "$f")"
done
for n in kinematics actuator_limiter; do
  take "common/platform/include/motioncue/platform/$n.hpp" "$tmp/base/motioncue/platform/$n.hpp"
  take "common/platform/src/$n.cpp" "$tmp/src/platform_$n.cpp"
done

inc="-I$tmp"
for d in math washout config platform files; do inc="$inc -I$src/common/$d/include"; done
flags="-std=c++17 -O2 -g -DNDEBUG -isystem /usr/include/eigen3 $inc"
# Each side with its library's flags: the platform's -fno-math-errno (common/platform/CMakeLists.txt).
for f in "$tmp"/src/*.cpp; do
  extra=""
  case "$f" in */platform_*) extra="-fno-math-errno" ;; esac
  # shellcheck disable=SC2086
  c++ $flags $extra -c "$f" -o "${f%.cpp}.o"
done
# shellcheck disable=SC2086
c++ $flags -DMOTIONCUE_CONFIG_DIR="\"$src/configs\"" \
  "$src/tests/benchmarks/compare/compare_main.cpp" "$tmp"/src/*.o \
  "$build/common/config/libmotioncue_config.a" "$build/common/platform/libmotioncue_platform.a" \
  "$build/common/washout/libmotioncue_washout.a" "$build/common/files/libmotioncue_files.a" \
  -lyaml-cpp -lbenchmark -lpthread -o "$tmp/compare"

"$tmp/compare" --benchmark_repetitions=15 --benchmark_min_time=0.1 \
  --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true \
  --benchmark_format=csv "$@" 2>/dev/null | awk -F, -v rev="$rev" '
  $1 ~ /_median"$/ {
    name = $1; gsub(/"|_median/, "", name); t[name] = $4
    if (name !~ /^base_/) order[++n] = name
  }
  END {
    printf "%-20s %12s %12s %7s\n", "", "this build", rev, "ratio"
    for (i = 1; i <= n; ++i) {
      a = order[i]; b = "base_" a
      printf "%-20s %9.1f ns %9.1f ns %7.2f\n", a, t[a], t[b], t[a] / t[b]
    }
  }'
