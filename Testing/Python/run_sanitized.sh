#!/bin/bash
# The filter's tests under AddressSanitizer and UBSan: builds the plugin with
# both (build-asan-paraview/), then runs test_filter.py and test_bad_input.py
# in pvpython with the sanitizers' runtimes preloaded (ParaView itself is not
# instrumented; leak checking is off, since ParaView and Python keep memory
# to the end). About 4 minutes to build and 1.5 to run on 2 cores.
#   bash Testing/Python/run_sanitized.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build="$root/build-asan-paraview"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBVR_SANITIZE=ON >/dev/null
ninja -C "$build" PBVR pbvr-bench
export LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)"
export ASAN_OPTIONS=detect_leaks=0:halt_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
plugin="$build/lib/paraview-plugins/PBVR/PBVR.so"
pvpython "$root/Testing/Python/test_bad_input.py" "$plugin"
pvpython "$root/Testing/Python/test_filter.py" "$plugin" "$build/bin/pbvr-bench" "$root/../shared/data"
echo "the filter's tests passed under ASan and UBSan"
