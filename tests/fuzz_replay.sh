#!/bin/sh
# Replay the fuzz corpus (tests/fuzz_corpus/*.txt) through BUILD_DIR/fuzz_scene
# and BUILD_DIR/fuzz_scene_float, the stand-alone drivers of tests/fuzz_scene.c
# (this script compiles nothing). One process per file and precision, so a
# sanitizer abort stops only that run. Prints a line per run and
# "N passed, N failed" (N runs: files x 2); exits 1 if any failed.
#   sh tests/fuzz_replay.sh build
# FUZZ_TIMEOUT (seconds, default 10) is the harness's time bound per input.
dir=${1:?usage: fuzz_replay.sh BUILD_DIR}
corpus=$(dirname "$0")/fuzz_corpus
timeout=${FUZZ_TIMEOUT:-10}
pass=0
fail=0
for b in fuzz_scene fuzz_scene_float; do
    if [ ! -x "$dir/$b" ]; then
        echo "fuzz_replay.sh: $dir/$b not built" >&2
        exit 2
    fi
done
for f in "$corpus"/*.txt; do
    name=$(basename "$f")
    for b in fuzz_scene fuzz_scene_float; do
        out=$("$dir/$b" --timeout "$timeout" "$f" 2>&1)
        rc=$?
        if [ $rc -eq 0 ]; then
            pass=$((pass + 1))
            printf 'ok   %-18s %s\n' "$b" "$name"
        else
            fail=$((fail + 1))
            # the oracle's line, else the sanitizer's summary, else the last line
            why=$(printf '%s\n' "$out" | sed -n 's/^FAIL [^:]*: //p' | head -n 1)
            [ -n "$why" ] || why=$(printf '%s\n' "$out" | grep -m 1 '^SUMMARY:\|runtime error' )
            [ -n "$why" ] || why="exit $rc: $(printf '%s\n' "$out" | tail -n 1)"
            printf 'FAIL %-18s %s: %s\n' "$b" "$name" "$why"
        fi
    done
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
