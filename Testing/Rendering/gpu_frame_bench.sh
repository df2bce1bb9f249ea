#!/usr/bin/env bash
# The frame benchmark on a machine with a GPU: both paths, the same sweep as
# docs/cpu-rendering.md, the OpenGL path up to 100 M particles.
#   bash Testing/Rendering/gpu_frame_bench.sh [OUT.csv=gpu-frame-bench.csv] [pbvr-frame-bench options]
# This VTK draws through GLX only (no EGL): DISPLAY must be an X server on
# the GPU (Xorg with the vendor's driver, or VirtualGL). Under Xvfb the
# renderer is llvmpipe and the script says so; the CSV's renderer column
# records what drew either way.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-gpu-frame-bench.csv}
shift || true
bash .ci/setup
if [ -z "${DISPLAY:-}" ]; then
  echo "gpu_frame_bench: no DISPLAY; starting Xvfb, so OpenGL is llvmpipe, not the GPU" >&2
  source .ci/xvfb
fi
glxinfo -B 2>/dev/null | grep -E "OpenGL (vendor|renderer)" >&2 || true
build/bin/pbvr-frame-bench --gl-max 2e8 "$@" | tee "$out"
/usr/bin/python3 Testing/Rendering/pbvr_frame_chart.py "${out%.csv}.png" "$out"
