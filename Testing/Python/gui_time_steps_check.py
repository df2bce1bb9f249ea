"""Run from the GUI's Python shell by gui_time_steps.xml after each step
(`step` is given by the caller). It reads, never sets, the display:
  opened    the series is shown as PBVR at its first step, sampled, and
            the step kept;
  played    Play went through the six steps to the last: each step was
            sampled once (five more samplings), all six are kept, and the
            last step, where the view stayed, is refined past its kept
            passes;
  replayed  Play again went through the six steps from the kept ones
            (KeptStepsShown up by at least five) with one sampling: the
            last step's, sampled again once the view stayed on it so that
            its picture is finished again; that picture is within MAX_RMSE
            levels of the first play's last one (the GUI's steps stop at
            the noise target at a step's end: the passes may differ).
A screenshot of the view at its own size is kept at each step
(PBVR_GUI_DIR). Writes PBVR_GUI_TIME_STEPS_OK after the last step, or
PBVR_GUI_FAIL lines; the state between steps is kept in `builtins`."""
import builtins
import os
import sys

from paraview.simple import FindSource, GetActiveView, GetAnimationScene, GetDisplayProperties, SaveScreenshot

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # run by runpy from the shell
from pbvr_gui_shot import OUT, finish, lit, rmse, write  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402

STEPS = 6
MAX_RMSE = 1.5  # 8-bit levels; both pictures' noise left is under the Noise Target of 4
failures = []


def screenshot(view, name):
    path = os.path.join(OUT, "gui-time-steps-%s.png" % name)
    SaveScreenshot(path, view, TransparentBackground=0)
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)


view = GetActiveView()
source = FindSource("peak-16-series.pvd")
display = GetDisplayProperties(source, view)
display.UpdatePropertyInformation()
get = lambda name: display.GetProperty(name).GetData()  # noqa: E731
now = dict(time=GetAnimationScene().AnimationTime, samplings=get("NumberOfSamplings"),
           kept=get("CachedSteps"), shown=get("KeptStepsShown"), passes=get("DrawnPasses"),
           sampled_R=get("SampledRepeatLevel"), refining=get("Refining"), noise=get("NoiseLeft"))
finished = now["refining"] == 0 and 0 <= now["noise"] <= display.NoiseTarget or now["passes"] == display.RepeatLevel
state = getattr(builtins, "_pbvr_gui_time_steps", {})
picture = screenshot(view, step)  # noqa: F821 (given by runpy)
write("%s: %s, %.1f %% lit\n" % (step, now, 100 * lit(picture)))  # noqa: F821
if lit(picture) < 0.02:
    failures.append("%s: the picture is empty" % step)  # noqa: F821
if step == "opened":  # noqa: F821
    if not (display.Representation == "PBVR" and now["time"] == 0 and now["samplings"] >= 1 and now["kept"] == 1):
        failures.append("opened: %s as %s" % (now, display.Representation))
elif step == "played":  # noqa: F821
    if now["time"] != STEPS - 1:
        failures.append("Play did not reach the last step (time %s)" % now["time"])
    if now["samplings"] - state["samplings"] != STEPS - 1 or now["kept"] != STEPS:
        failures.append("the first play sampled %d times (not %d) and kept %d steps"
                        % (now["samplings"] - state["samplings"], STEPS - 1, now["kept"]))
    if not finished:
        failures.append("the last step's picture is not finished: %s" % now)
elif step == "replayed":  # noqa: F821
    if now["time"] != STEPS - 1:
        failures.append("Play again did not reach the last step (time %s)" % now["time"])
    if now["shown"] - state["shown"] < STEPS - 1:
        failures.append("Play again drew %d steps from the kept ones" % (now["shown"] - state["shown"]))
    if not (finished and now["samplings"] - state["samplings"] == 1):
        failures.append("the last step is not sampled again and finished: %s" % now)
    difference = rmse(picture, state["picture"])
    write("replayed: RMSE %.3f levels against the first play's last picture\n" % difference)
    if difference > MAX_RMSE:
        failures.append("the last step's picture is %.3f levels from the first play's (above %.1f)"
                        % (difference, MAX_RMSE))
elif step == "back":  # noqa: F821
    if not (now["time"] == STEPS - 2 and now["shown"] == state["shown"] + 1):
        failures.append("Previous Frame: %s, not step %d from the kept steps" % (now, STEPS - 2))
now["picture"] = picture
builtins._pbvr_gui_time_steps = now
if failures or step == "back":  # noqa: F821
    finish(failures, "PBVR_GUI_TIME_STEPS_OK")
