"""Run from the GUI's Python shell by gui_representation.xml, after the
combo box was set to "PBVR": checks the display's representation and renders.
Writes to the process's stdout (the shell captures print), which ctest matches."""
import sys

from paraview.simple import *

display = GetDisplayProperties(FindSource("PBVRLayeredSampling1"), GetActiveView())
Render()
if display.Representation == "PBVR":
    sys.__stdout__.write("PBVR_GUI_REPRESENTATION_OK: the combo box applied %s\n" % display.Representation)
else:
    sys.__stdout__.write("PBVR_GUI_FAIL the representation is %s\n" % display.Representation)
sys.__stdout__.flush()
