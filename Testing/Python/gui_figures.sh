#!/usr/bin/env bash
# The README's GUI screenshot of the drawing settings, from the real window:
# ParaView opens spx.vtu as File > Open and Apply do (gui_pbvr_setup.py),
# then XML playback picks PBVR in the representation combo box, turns on the
# advanced properties (the gear) and searches "Render Path"; the Python
# shell checks that the CPU path drew (Xvfb's OpenGL is llvmpipe) and takes
# the screenshot with xwd.
#   bash Testing/Python/gui_figures.sh [BUILD_DIR=build] [DATA_DIR=../shared/data]
# Needs x11-apps (xwd) and imagemagick (/usr/bin/convert); writes
# docs/figures/gui-pbvr-render-path.png, gui-pbvr-zoomed.png, gui-pbvr-opacity-array.png,
# gui-pbvr-time-steps.png and gui-pbvr-progress-bar.png.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
data=${2:-../shared/data}
work=$(mktemp -d)
trap 'kill $xvfb 2>/dev/null; rm -rf "$work"' EXIT
Xvfb :77 -screen 0 1600x1000x24 -nolisten tcp -noreset &
xvfb=$!
sleep 2
# ParaView playing $work/$1.xml (with the further arguments); the check
# wrote $work/$2.txt.
gui() {
  local xml=$1 result=$2
  shift 2
  DISPLAY=:77 PBVR_GUI_DATA="${gui_mesh:-$data/spx.vtu}" PBVR_GUI_DIR="$work/gui" \
    paraview --dr --plugin-search-paths="$build/lib/paraview-plugins/PBVR" --plugins=PBVR \
    "$@" --test-script="$work/$xml.xml" --exit 2>&1 | grep -E "Traceback|Error|FAILED" || true
  cat "$work/$result.txt"
  grep -q ": ok" "$work/$result.txt"
  echo "wrote $out"
}
# The same on spx.vtu, opened as File > Open and Apply do.
play() { gui "$1" "$2" --script=Testing/Python/gui_pbvr_setup.py; }
# The window's screenshot, trimmed, to the PNG named after it (run by the
# Python shell's checks).
grab="xwd -root -display :77 -out $work/window.xwd && /usr/bin/convert xwd:$work/window.xwd -trim +repage"
out=$PWD/docs/figures/gui-pbvr-render-path.png
cat > "$work/shot.py" <<EOF
import subprocess
from paraview.simple import *
d = GetDisplayProperties(GetActiveSource(), GetActiveView())
d.UpdatePropertyInformation()
path = d.GetProperty("LastRenderPath").GetData()
subprocess.run(["sh", "-c", "$grab $out"], check=True)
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
play shot result

# The README's GUI screenshot of a zoom: the same opening, PBVR picked, then
# a right-button drag in the render view (ParaView's zoom in) by XML
# playback; the still frame at the release samples for the view. The Python
# shell checks that it sampled again with particles of at most 1.5 pixels
# and takes the screenshot. Writes docs/figures/gui-pbvr-zoomed.png.
out=$PWD/docs/figures/gui-pbvr-zoomed.png
cat > "$work/zoom.py" <<EOF2
import subprocess
from paraview.simple import *
d = GetDisplayProperties(GetActiveSource(), GetActiveView())
d.UpdatePropertyInformation()
n = d.GetProperty("NumberOfSamplings").GetData()
sides = d.GetProperty("ParticlePixels").GetData()
subprocess.run(["sh", "-c", "$grab $out"], check=True)
ok = n == 2 and 0.7 <= sides[0] <= sides[1] <= 1.5
open("$work/zoom.txt", "w").write("NumberOfSamplings %d, particles %.2f to %.2f pixels: %s\\n" % (n, sides[0], sides[1], "ok" if ok else "FAILED"))
EOF2
viewport=pqClientMainWindow/centralwidget/MultiViewWidget/CoreWidget/qt_tabwidget_stackedwidget/MultiViewWidget1/Container/Frame.0/CentralWidgetFrame/Viewport
{
  echo '<?xml version="1.0" ?>'
  echo '<pqevents>'
  echo '  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="PBVR" />'
  echo "  <pqevent object=\"$viewport\" command=\"mousePress\" arguments=\"(0.5,0.5,2,2,0)\" />"
  for y in 0.5 0.55 0.6 0.65 0.7 0.75 0.8; do
    echo "  <pqevent object=\"$viewport\" command=\"mouseMove\" arguments=\"(0.5,$y,2,0,0)\" />"
  done
  echo "  <pqevent object=\"$viewport\" command=\"mouseRelease\" arguments=\"(0.5,0.8,2,2,0)\" />"
  echo "  <pqevent object=\"pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget\" command=\"executeCommand\" arguments=\"import runpy; runpy.run_path('$work/zoom.py')\" />"
  echo '</pqevents>'
} > "$work/zoom.xml"
play zoom zoom

# The screenshot of a separate opacity array: File > Open of make_meshes.py's
# peak-16-position.vtu (from BUILD_DIR's test meshes: `ctest -R
# synthetic.meshes` makes them), Apply, PBVR and "position" picked in the
# toolbars, the advanced properties shown, Use Separate Opacity Array
# ticked and "scalar" picked, all by XML playback; the Python shell checks
# that the display samples by "scalar" and takes the screenshot. Writes
# docs/figures/gui-pbvr-opacity-array.png.
out=$PWD/docs/figures/gui-pbvr-opacity-array.png
mesh=$PWD/$build/Testing/Python/meshes/peak-16-position.vtu
cat > "$work/opacity.py" <<EOF3
import subprocess
from paraview.simple import *
d = GetDisplayProperties(GetActiveSource(), GetActiveView())
ok = d.UseSeparateOpacityArray == 1 and d.OpacityArrayName[1] == "scalar" and d.ColorArrayName[1] == "position"
subprocess.run(["sh", "-c", "$grab $out"], check=True)
open("$work/opacity.txt", "w").write("colour by %s, opacity by %s: %s\\n" % (d.ColorArrayName[1], d.OpacityArrayName[1], "ok" if ok else "FAILED"))
EOF3
panel=pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel
cat > "$work/opacity.xml" <<EOF3
<?xml version="1.0" ?>
<pqevents>
  <pqevent object="pqClientMainWindow/MainControlsToolbar/actionOpenData" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/FileOpenDialog" command="filesSelected" arguments="$mesh" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="PBVR" />
  <pqevent object="pqClientMainWindow/variableToolbar/displayColor/Variables" command="set_string" arguments="position" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="Opacity Array" />
  <pqevent object="$panel/UseSeparateOpacityArray/CheckBox" command="set_boolean" arguments="true" />
  <pqevent object="$panel/OpacityArrayName/ComboBox" command="activated" arguments="scalar" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import runpy; runpy.run_path('$work/opacity.py')" />
</pqevents>
EOF3
gui opacity opacity

# The screenshot of a time series played again: File > Open of make_meshes.py's
# peak-16-series.pvd (six steps), Apply, PBVR picked, Play, and Play again
# once it stopped, the advanced properties shown and searched for "Time
# Step" (the budget of the steps kept), all by XML playback; the Python
# shell checks that the second play drew every step from the kept ones and
# takes the screenshot. Writes docs/figures/gui-pbvr-time-steps.png.
out=$PWD/docs/figures/gui-pbvr-time-steps.png
series=$PWD/$build/Testing/Python/meshes/peak-16-series.pvd
cat > "$work/steps.py" <<EOF4
import subprocess
from paraview.simple import *
d = GetDisplayProperties(GetActiveSource(), GetActiveView())
d.UpdatePropertyInformation()
shown, kept = d.GetProperty("KeptStepsShown").GetData(), d.GetProperty("CachedSteps").GetData()
subprocess.run(["sh", "-c", "$grab $out"], check=True)
ok = shown >= 5 and kept == 6
open("$work/steps.txt", "w").write("steps shown from the kept ones %d, kept %d: %s\\n" % (shown, kept, "ok" if ok else "FAILED"))
EOF4
cat > "$work/steps.xml" <<EOF4
<?xml version="1.0" ?>
<pqevents>
  <pqevent object="pqClientMainWindow/MainControlsToolbar/actionOpenData" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/FileOpenDialog" command="filesSelected" arguments="$series" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="PBVR" />
  <pqevent object="pqClientMainWindow/VCRToolbar/actionVCRPlay" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="10000" />
  <pqevent object="pqClientMainWindow/VCRToolbar/actionVCRPlay" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="10000" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="Time Step" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import runpy; runpy.run_path('$work/steps.py')" />
</pqevents>
EOF4
gui steps steps

# The screenshot of a refinement in ParaView's progress bar: a 48-cube
# Marschner-Lobb mesh of pbvr-make-mesh (552,960 tets; its refinement takes
# a while), opened the same way, PBVR picked by XML playback, then nothing
# clicked; the Python
# shell checks that the view is still refining its picture and takes the
# screenshot (the status bar shows the passes drawn and the noise left).
# Writes docs/figures/gui-pbvr-progress-bar.png.
out=$PWD/docs/figures/gui-pbvr-progress-bar.png
cat > "$work/bar.py" <<EOF5
import subprocess
from paraview.simple import *
d = GetDisplayProperties(GetActiveSource(), GetActiveView())
d.UpdatePropertyInformation()
passes, noise, refining = [d.GetProperty(n).GetData() for n in ("DrawnPasses", "NoiseLeft", "Refining")]
shown = open("$work/bar-log.txt").read().splitlines()[-1]
subprocess.run(["sh", "-c", "$grab $out"], check=True)
# The bar shows the last frame whose end it has seen: this one, or the one before.
bar = int(shown.split("PBVR: ")[1].split(" ")[0]) if "PBVR: " in shown else 0
ok = refining and 0 < bar <= passes
open("$work/bar.txt", "w").write("%d passes, noise %.2f, refining %d; the bar: %s: %s\\n" % (passes, noise, refining, shown, "ok" if ok else "FAILED"))
EOF5
cat > "$work/bar.xml" <<EOF5
<?xml version="1.0" ?>
<pqevents>
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="PBVR" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import runpy; runpy.run_path('$work/bar.py')" />
</pqevents>
EOF5
"$build/bin/pbvr-make-mesh" "$work/ml48.pvtu" 48 1 marschner-lobb > /dev/null
gui_mesh=$work/ml48_0.vtu PBVR_PROGRESS_LOG=$work/bar-log.txt play bar bar
