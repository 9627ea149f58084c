#!/usr/bin/env bash
# Fuzz smoke run (the last stage of .ci/run): every fuzz/fuzz_<x>.c target's
# libFuzzer program from build-asan runs for a short time on a copy of its seed
# corpus, with the NIFF dictionary. Fails if a target is missing, crashes,
# leaks, times out or breaks a property (the targets abort()). Run from the
# repository root after building build-asan with -DNIFF_BUILD_FUZZ=ON and clang.
#
#   NIFF_FUZZ_SECONDS  seconds per target (default 25; 4 targets: ~2 minutes)
#   NIFF_FUZZ_BUILD    build directory (default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${NIFF_FUZZ_SECONDS:-25}
build=${NIFF_FUZZ_BUILD:-build-asan}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

targets=()
for source in fuzz/fuzz_*.c; do
    targets+=("$(basename "$source" .c)")
done
if ((${#targets[@]} == 0)); then
    echo "fuzz/smoke.sh: no fuzz targets" >&2
    exit 1
fi

failed=()
for name in "${targets[@]}"; do
    program="$build/${name}_libfuzzer"
    if [[ ! -x "$program" ]]; then
        echo "fuzz/smoke.sh: $program is missing (configure $build with clang and -DNIFF_BUILD_FUZZ=ON)" >&2
        exit 1
    fi
    # The corpus is copied: libFuzzer adds what it finds to the directory it is given.
    corpus="$work/corpus-$name"
    mkdir -p "$corpus" "$work/artifacts"
    if [[ -d "fuzz/corpus/$name" ]]; then cp -R "fuzz/corpus/$name/." "$corpus/"; fi
    log="$work/$name.log"
    echo "== $name: ${seconds} s"
    status=0
    # -rss_limit_mb stays well above the targets' own 64 MiB model budget;
    # -timeout catches a hang in one input (the slowest seed takes milliseconds).
    "$program" -max_total_time="$seconds" -dict=fuzz/niff.dict -rss_limit_mb=2048 \
        -timeout=10 -print_final_stats=1 -artifact_prefix="$work/artifacts/$name-" \
        "$corpus" >"$log" 2>&1 || status=$?
    grep -E '^#[0-9]+[[:space:]]+DONE|^stat::number_of_executed_units|^stat::peak_rss_mb' "$log" || true
    if ((status != 0)); then
        echo "fuzz/smoke.sh: $name failed (exit $status):" >&2
        tail -n 60 "$log" >&2
        for a in "$work/artifacts/$name-"*; do
            [[ -e "$a" ]] || continue
            echo "-- $(basename "$a") ($(wc -c <"$a") bytes), as hex:" >&2
            od -An -tx1 -v "$a" >&2 # whole: CI prints nothing else to replay it from
        done
        failed+=("$name")
    fi
done

if ((${#failed[@]})); then
    echo "fuzz/smoke.sh: failed: ${failed[*]}; replay an input with $build/<target> FILE" >&2
    exit 1
fi
echo "fuzz/smoke.sh: ${#targets[@]} targets, ${seconds} s each, no findings"
