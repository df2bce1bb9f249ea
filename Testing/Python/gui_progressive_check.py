"""Run from the GUI's Python shell by gui_progressive.xml after each step
(`step` is given by the caller). It reads, never sets, the display:
  picked      PBVR drew its kept passes and more (it refines by itself);
  later       with nothing clicked, no fewer passes, the same refinement;
  finished    the refinement stopped by itself: the noise left is at most
              the Noise Target (or Repeat Level passes are drawn), after at
              at least two still frames that added passes with nothing
              clicked, whose noise left fell (RefinementHistory);
  dragged     the mouse drag moved the camera and started a refinement
              again (RefinementCount up);
  refinished  finished again, the same way, on the new view.
At finished and refinished, ParaView's progress bar (the status bar's) must
have shown the refinement: what its label held at each frame is in the
file PBVR_PROGRESS_LOG (written by the plugin's GUI part); each refinement
shows its frames' passes and noise with a percentage below 100 that does
not fall, and hands the bar back when it is finished.
A screenshot of the view is kept at each step (PBVR_GUI_DIR). Writes
PBVR_GUI_PROGRESSIVE_OK after the last step, or PBVR_GUI_FAIL with the
reason, to the process's stdout for ctest; the state between steps is
kept in the shell's own namespace (`builtins`)."""
import builtins
import os
import re
import sys
import traceback

import numpy
from paraview.simple import GetActiveSource, GetActiveView, GetDisplayProperties, SaveScreenshot
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


def say(text):
    sys.__stdout__.write(text + "\n")
    sys.__stdout__.flush()


def screenshot(view, name):
    path = os.path.join(os.environ["PBVR_GUI_DIR"], "gui-progressive-%s.png" % name)
    SaveScreenshot(path, view, TransparentBackground=0)
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    return vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)


def progress_bar_refinements():
    """The progress bar's refinements from the log: each a list of (percent, passes, noise), and
    whether the bar was handed back after it."""
    shown, done = [[]], []
    with open(os.environ["PBVR_PROGRESS_LOG"]) as f:
        for line in f:
            percent, text = line.rstrip("\n").split("\t")
            if int(percent) < 0:
                done.append(shown[-1])
                shown.append([])
                continue
            m = re.fullmatch(r"PBVR: (\d+) passes, noise ([0-9.]+) levels \(target [0-9.]+\)", text)
            shown[-1].append((int(percent), int(m.group(1)) if m else -1, float(m.group(2)) if m else -1.0))
    return done


def progress_bar_problems(frames, refinements):
    """What is wrong with the bar's last refinement against the view's frames ((passes, noise))."""
    if len(refinements) < (2 if step == "refinished" else 1):  # noqa: F821
        return ["the progress bar showed %d finished refinements" % len(refinements)]
    last = refinements[-1]
    if not last:
        return ["the progress bar showed nothing of the refinement"]
    problems = []
    for percent, passes, noise in last:
        if not (0 <= percent < 100 and any(p == passes and abs(n - noise) < 0.006 for p, n in frames)):
            problems.append("the bar showed %d %%, %d passes, noise %.2f: not a frame of the refinement %s"
                            % (percent, passes, noise, frames))
    if any(b[0] < a[0] for a, b in zip(last, last[1:])):
        problems.append("the bar's percentage fell: %s" % last)
    return problems


def check():
    view = GetActiveView()
    display = GetDisplayProperties(GetActiveSource(), view)
    display.UpdatePropertyInformation()
    get = lambda name: display.GetProperty(name).GetData()
    passes, noise, refining = int(get("DrawnPasses")), float(get("NoiseLeft")), int(get("Refining"))
    kept, target, most = int(get("SampledRepeatLevel")), display.NoiseTarget, display.RepeatLevel
    count, history = int(get("RefinementCount")), list(get("RefinementHistory"))
    frames = [(int(history[k]), history[k + 1]) for k in range(0, len(history) - 1, 2)]
    rising = sorted(set(f for f in frames), key=lambda f: f[0])  # the frames that added passes
    position = view.GetActiveCamera().GetPosition()
    state = getattr(builtins, "_pbvr_gui_progressive", {})
    problems = []
    done = refining == 0 and (noise <= target or passes == most)
    if step == "picked":  # noqa: F821 (given by runpy)
        if not (display.Refine and passes > kept >= 1 and count >= 1):
            problems.append("no progressive passes after picking PBVR (%d passes, %d kept)" % (passes, kept))
    elif step == "later":  # noqa: F821
        if not (passes >= state["passes"] and count == state["count"]):
            problems.append("passes %d -> %d, refinements %d -> %d with nothing clicked"
                            % (state["passes"], passes, state["count"], count))
    elif step in ("finished", "refinished"):  # noqa: F821
        if not done:
            problems.append("not finished: %d passes, noise %.2f (target %.1f), refining %d"
                            % (passes, noise, target, refining))
        steps = [p for p, _ in rising]
        if not (len(steps) >= 2 and len(set(steps)) == len(steps) and rising[-1][1] < rising[0][1] and
                all(b[1] <= 1.05 * a[1] for a, b in zip(rising, rising[1:]))):
            problems.append("the frames of the refinement did not add passes and lower the noise in "
                            "two steps or more: %s" % rising)
        bar = progress_bar_refinements()
        problems += progress_bar_problems(rising, bar)
    elif step == "dragged":  # noqa: F821
        if position == state["position"]:
            problems.append("the drag did not move the camera")
        if not count > state["count"]:
            problems.append("the drag did not start a refinement again (%d refinements)" % count)
    image = screenshot(view, step)  # noqa: F821
    lit = int(numpy.any(image != image[0], axis=1).sum())
    if lit < 1000:
        problems.append("only %d pixels differ from the background" % lit)
    if step == "refinished" and numpy.array_equal(image, state["image"]):  # noqa: F821
        problems.append("the finished picture of the new view is the old one")
    builtins._pbvr_gui_progressive = {"passes": passes, "noise": noise, "position": position, "count": count,
                                      "image": image if step == "finished" else state.get("image")}  # noqa: F821
    if problems:
        say("PBVR_GUI_FAIL %s: %s" % (step, "; ".join(problems)))  # noqa: F821
        return
    say("%s: %d passes drawn (%d kept), noise left %.2f levels (target %.1f), refining %d, refinement %d, "
        "its frames %s, %d pixels lit%s"
        % (step, passes, kept, noise, target, refining, count,  # noqa: F821
           " ".join("%d:%.2f" % f for f in rising), lit,
           "; the progress bar showed %s, then handed back" % " ".join("%d:%.2f (%d %%)" % (p, n, c) for c, p, n in bar[-1])
           if step in ("finished", "refinished") else ""))
    if step == "refinished":  # noqa: F821
        say("PBVR_GUI_PROGRESSIVE_OK")


try:
    check()
except Exception:  # the shell would keep it to itself: say it where ctest looks
    say("PBVR_GUI_FAIL " + traceback.format_exc().replace("\n", " | "))
