#!/usr/bin/env bash
# Prints the CMake arguments of the sanitizer build (build-sanitize/), shared by
# scripts/test.sh --sanitize and scripts/fuzz.sh so that one build serves both: clang with
# -fsanitize=address,undefined everywhere plus libFuzzer's coverage instrumentation
# (fuzzer-no-link), the fuzz/ targets, no benchmarks.
echo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCURVIFY_SANITIZE=ON -DCURVIFY_BUILD_FUZZERS=ON -DCURVIFY_BUILD_BENCH=OFF
