"""What a pipeline update writes to VTK's output window, for the tests that
assert the filter's errors and warnings by their text."""
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow


def messages(update):
    """What update() writes to VTK's output window (errors and warnings).
    pvpython prints through that window too, so it is swapped only here."""
    original = vtkOutputWindow.GetInstance()
    log = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(log)
    try:
        update()
    finally:
        vtkOutputWindow.SetInstance(original)
    return log.GetOutput()
