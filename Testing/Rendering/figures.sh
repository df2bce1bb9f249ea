#!/usr/bin/env bash
# The README's pictures: the ray-caster comparison, the isosurface case and
# the main job's picture, into Testing/Rendering/figures/.
#   bash Testing/Rendering/figures.sh [BUILD_DIR=build] [DATA_DIR=../shared/data]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
data=${2:-../shared/data}
source .ci/xvfb
png=$(mktemp -d)
"$build/bin/TestPBVRRayCaster" "$data" spx 0.05 "$png"
"$build/bin/TestPBVRRayCaster" "$data" bluntfin 0.05 "$png"
"$build/bin/TestPBVRIsosurface" 0.98 0.80 "$png"
pvbatch Testing/Python/pbvr_picture.py "$build/lib/paraview-plugins/PBVR/PBVR.so" "$png/main-job.png"
/usr/bin/python3 Testing/Rendering/pbvr_figure_sheets.py "$png" Testing/Rendering/figures
rm -rf "$png"
