"""Set-up of the GUI tests gui.pbvr, gui.sampling_method and gui.view_zoom
(paraview --script): only what File > Open of the .vtu and Apply give (the
reader, named after the file as the GUI names it, shown with its defaults,
coloured by its point array, rendered); no PBVR property is set here. The
test's XML then does the rest as a person would.

Reads from the environment (ctest's ENVIRONMENT property sets them):
  PBVR_GUI_DATA  the .vtu to open (spx.vtu, or the .synthetic variants'
                 peak-16.vtu, make_meshes.py); when it is absent, prints
                 PBVR_GUI_SKIP and ends the process (ctest skips the test)
  PBVR_GUI_DIR   the folder for the state file and the screenshots, emptied here
"""
import json
import os
import sys

data = os.environ.get("PBVR_GUI_DATA", "")
if not data or not os.path.isfile(data):
    sys.__stdout__.write("PBVR_GUI_SKIP: no data set at '%s'\n" % data)
    sys.__stdout__.flush()
    os._exit(0)  # nothing to play back: end before the XML runs

out = os.environ["PBVR_GUI_DIR"]
os.makedirs(out, exist_ok=True)
for name in os.listdir(out):
    if name.startswith("gui-pbvr-") and name.endswith(".png") or name in ("state.json", "progress-bar.txt"):
        os.remove(os.path.join(out, name))
with open(os.path.join(out, "state.json"), "w") as f:
    json.dump({"failures": [], "steps": []}, f)

from paraview.simple import *

reader = XMLUnstructuredGridReader(registrationName=os.path.basename(data), FileName=[data])
view = GetActiveViewOrCreate("RenderView")
Show(reader, view)
Render(view)
