#!/usr/bin/env bash
# Builds one libFuzzer target of tests/fuzz (the fuzz preset: clang-14, ASan + UBSan) and runs it
# for SECONDS on a copy of its seeds: tests/corpus/<loader>/, the repository's valid examples and
# tests/fuzz/seeds/TARGET/. The fuzzer works in build/fuzz/corpus/TARGET (the seeds in the
# repository are never written to) and writes crashes to build/fuzz/crashes/TARGET/.
# Prints the executions and every crash file; non-zero when the fuzzer found one.
# Usage: tools/fuzz.sh TARGET SECONDS [libFuzzer options, e.g. -runs=1000000]
#   TARGET: scene_json parameter_json pcd library_metadata laser_photo_labels cnn_config
#   SECONDS 0: no time limit (stop by -runs=N).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -ge 2 ] || { sed -n '2,9p' "${BASH_SOURCE[0]}" >&2; exit 2; }
target="$1"
seconds="$2"
shift 2

# The seeds of each target: files, or library folders (their metadata.json).
declare -A seeds=(
    [scene_json]="tests/corpus/scene resources/scenes"
    [parameter_json]="tests/corpus/params tests/data/params-missing-laser-weights.json"
    [pcd]="tests/corpus/pcd"
    [library_metadata]="tests/corpus/library tests/data/library-dir-with-a-bad-library"
    [laser_photo_labels]="tests/corpus/labels resources/labels"
    [cnn_config]="tests/corpus/model-config resources/models/yolo-fastest-1.1-coco.json"
)
[ -n "${seeds[$target]+set}" ] || { echo "fuzz: unknown target '$target'" >&2; exit 2; }

# Inputs up to 8 KiB (a later -max_len overrides it): the 160 KB nesting seeds of the corpus
# would otherwise set the limit and slow every run 60-fold; the corpus test runs them.
max_len=8192

install_missing() {
    local missing=()
    for p in clang-14 libfuzzer-14-dev; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
            missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return
    local sudo_cmd=()
    [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
    echo "fuzz: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    "${sudo_cmd[@]}" apt-get update -q
    "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Copies the seeds into a fresh working corpus, one file each (a folder's metadata.json under
# the folder's name), so that libFuzzer's additions never land in the repository. Seeds above
# the 8 KiB input limit (the 160 KB nesting cases) are left to the corpus test: cut to 8 KiB they
# are only unclosed brackets, and the fuzzer would spend its time nesting deeper.
copy_seeds() {
    local work="$1"
    rm -rf "$work"
    mkdir -p "$work"
    for source in ${seeds[$target]} "tests/fuzz/seeds/$target"; do
        [ -e "$root/$source" ] || continue
        find "$root/$source" -maxdepth 2 -type f -size -$((max_len + 1))c | while read -r file; do
            local rel="${file#"$root/$source"}"
            cp "$file" "$work/$(basename "$source")${rel//\//_}"
        done
    done
}

install_missing
"$root/tools/deps.sh" >/dev/null
cd "$root"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j 2 --target "fuzz_$target"

work="$root/build/fuzz/corpus/$target"
crashes="$root/build/fuzz/crashes/$target"
log="$root/build/fuzz/fuzz_$target.log"
copy_seeds "$work"
mkdir -p "$crashes"
stamp="$root/build/fuzz/fuzz_$target.started"
touch "$stamp"
echo "fuzz: $target for ${seconds}s on $(find "$work" -type f | wc -l) seeds; log $log"
# UBSan only reports and goes on unless told to stop; a report is a crash here.
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
rc=0
"$root/build/fuzz/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -max_len="$max_len" \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$crashes/" "$@" "$work" \
    >"$log" 2>&1 || rc=$?
executions="$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' ||
              grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#')"
echo "fuzz: $target: ${executions:-?} executions, exit $rc"
found="$(find "$crashes" -type f -newer "$stamp" | sort)"
if [ -n "$found" ]; then
    echo "fuzz: crash files:"
    echo "$found"
    grep -m 3 -E 'ERROR:|runtime error|terminate called|deadly signal' "$log" || true
    exit 1
fi
exit "$rc"
