#!/usr/bin/env bash
# Runs one libFuzzer target under ASan+UBSan (leaks checked) for SECONDS:
#   bash scripts/fuzz.sh scene_json|noise_spec|gltf|mesh|point_cloud SECONDS [libFuzzer flags...]
# Builds with clang-16 into build-fuzz/ (Debian: clang-16 libfuzzer-16-dev). The corpus
# grows in build-fuzz/corpus/TARGET, seeded from the project's own scenes and meshes
# (made here) and the hand-made broken files in fuzz/corpus/TARGET; crashing inputs go to
# build-fuzz/findings/TARGET/ (commit them as regression tests, see docs/RELIABILITY.md).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  echo "usage: $0 TARGET SECONDS [libFuzzer flags...]" >&2
  exit 2
fi
target=$1
seconds=$2
shift 2
case "$target" in scene_json | noise_spec | gltf | mesh | point_cloud) ;; *)
  echo "fuzz.sh: unknown target '$target' (scene_json, noise_spec, gltf, mesh, point_cloud)" >&2
  exit 2 ;;
esac
command -v clang++-16 >/dev/null || { echo "fuzz.sh: needs clang-16 and libfuzzer-16-dev (bash scripts/install-deps.sh --fuzz)" >&2; exit 1; }

build=build-fuzz
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++-16 \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DGABORTRACE_BUILD_TESTS=OFF -DGABORTRACE_BUILD_BENCHMARKS=OFF -DGABORTRACE_BUILD_FUZZERS=ON >/dev/null
fi
cmake --build "$build" --target "fuzz_$target"

# Seeds: the project's files (targets that pick a format by the first byte get it
# prepended), then the committed hand-made ones.
seeds=$build/seeds/$target
rm -rf "$seeds" && mkdir -p "$seeds"
prefixed() {  # prefixed BYTE FILE
  { printf "\\x$(printf %02x "$1")"; cat "$2"; } >"$seeds/$(basename "$2").$1"
}
case "$target" in
  scene_json) cp scenes/*.json "$seeds/" ;;
  noise_spec) find scenes docs tests -name '*.json' -path '*noise*' -exec cp {} "$seeds/" \; 2>/dev/null || true ;;
  gltf) for f in scenes/meshes/*.gltf; do prefixed 0 "$f"; done ;;
  mesh)
    i=0
    for ext in obj ply off stl; do
      for f in scenes/meshes/*."$ext" tests/geometry/data/*."$ext"; do [ -f "$f" ] && prefixed "$i" "$f"; done
      i=$((i + 1))
    done ;;
  point_cloud) for f in scenes/meshes/*.ply tests/geometry/data/*.ply; do [ -f "$f" ] && cp "$f" "$seeds/"; done ;;
esac
# Seeds over 64 KB (the big sample clouds and meshes) take seconds each under the
# sanitizers and coverage: they would only be timeouts, not findings. File formats are
# fuzzed up to 64 KB inputs for the same reason.
find "$seeds" -type f -size +64k -delete
len=()
case "$target" in gltf | mesh | point_cloud) len=(-max_len=65536) ;; esac
corpus=$build/corpus/$target findings=$build/findings/$target
mkdir -p "$corpus" "$findings"
dirs=("$corpus" "$seeds")
[ -d "fuzz/corpus/$target" ] && dirs+=("fuzz/corpus/$target")
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
exec "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=4096 \
  -artifact_prefix="$findings/" "${len[@]}" "$@" "${dirs[@]}"
