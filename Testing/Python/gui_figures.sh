#!/usr/bin/env bash
# The README's GUI screenshot of the drawing settings, from the real window:
# ParaView opens spx.vtu as File > Open and Apply do (gui_pbvr_setup.py),
# then XML playback picks PBVR in the representation combo box, turns on the
# advanced properties (the gear) and searches "Render Path"; the Python
# shell checks that the CPU path drew (Xvfb's OpenGL is llvmpipe) and takes
# the screenshot with xwd.
#   bash Testing/Python/gui_figures.sh [BUILD_DIR=build] [DATA_DIR=../shared/data]
# Needs x11-apps (xwd) and imagemagick (/usr/bin/convert); writes
# docs/figures/gui-pbvr-render-path.png.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
data=${2:-../shared/data}
work=$(mktemp -d)
trap 'kill $xvfb 2>/dev/null; rm -rf "$work"' EXIT
Xvfb :77 -screen 0 1600x1000x24 -nolisten tcp -noreset &
xvfb=$!
sleep 2
out=$PWD/docs/figures/gui-pbvr-render-path.png
cat > "$work/shot.py" <<EOF
import subprocess
from paraview.simple import *
d = GetDisplayProperties(GetActiveSource(), GetActiveView())
d.UpdatePropertyInformation()
path = d.GetProperty("LastRenderPath").GetData()
subprocess.run(["sh", "-c", "xwd -root -display :77 -out $work/s.xwd && /usr/bin/convert xwd:$work/s.xwd -trim +repage $out"], check=True)
open("$work/result.txt", "w").write("LastRenderPath %d (2: CPU): %s\\n" % (path, "ok" if path == 2 else "FAILED"))
EOF
cat > "$work/shot.xml" <<EOF
<?xml version="1.0" ?>
<pqevents>
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="PBVR" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="Render Path" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import runpy; runpy.run_path('$work/shot.py')" />
</pqevents>
EOF
DISPLAY=:77 PBVR_GUI_DATA="$data/spx.vtu" PBVR_GUI_DIR="$work/gui" \
  paraview --dr --plugin-search-paths="$build/lib/paraview-plugins/PBVR" --plugins=PBVR \
  --script=Testing/Python/gui_pbvr_setup.py --test-script="$work/shot.xml" --exit 2>&1 |
  grep -E "Traceback|Error|FAILED" || true
cat "$work/result.txt"
grep -q ": ok" "$work/result.txt"
echo "wrote $out"
