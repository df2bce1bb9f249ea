"""What the time-series tests share (test_time_series.py, test_time_steps.py):
a .pvd series shown as PBVR in a 256 x 256 view, coloured by an array,
with the animation scene following the data's steps; and a display's
information property read fresh."""
from paraview.simple import ColorBy, CreateRenderView, GetAnimationScene, PVDReader, Show


def show_series(series, array, repeat, budget):
    """The reader, view, PBVR display and animation scene."""
    reader = PVDReader(FileName=series)
    view = CreateRenderView()
    view.ViewSize = [256, 256]
    view.OrientationAxesVisibility = 0
    display = Show(reader, view)
    ColorBy(display, ("POINTS", array))
    display.SetRepresentationType("PBVR")
    display.RepeatLevel = repeat
    display.ParticleBudget = budget
    view.ResetCamera()
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    return reader, view, display, scene


def information(display, name):
    display.UpdatePropertyInformation()
    return display.GetProperty(name).GetData()
