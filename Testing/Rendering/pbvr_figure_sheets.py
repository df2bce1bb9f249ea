"""The README's picture sheets from the PNGs that figures.sh makes.

  python3 pbvr_figure_sheets.py PNG_DIR OUT_DIR
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mi
import matplotlib.pyplot as plt

png, out = sys.argv[1], sys.argv[2]

fig, ax = plt.subplots(2, 3, figsize=(9, 6.2))
for i, (name, gain, label) in enumerate([("bluntfin", 1, "Blunt Fin, smooth TF: "),
                                         ("spx", 5, "SPX, sharp peak (x5): ")]):
    for j, (suffix, title) in enumerate([("raycast", "vtkUnstructuredGridVolumeRayCastMapper"),
                                         ("r144", "PBVR, EXACT, R = 144"),
                                         ("pt", "vtkProjectedTetrahedraMapper")]):
        im = mi.imread("%s/%s-%s.png" % (png, name, suffix))[:, :, :3]
        ax[i][j].imshow((im * gain).clip(0, 1))
        ax[i][j].set_title((label if j == 0 else "") + title, fontsize=7)
        ax[i][j].axis("off")
fig.tight_layout()
fig.savefig("%s/pbvr-vs-raycast.png" % out, dpi=72)

fig, ax = plt.subplots(1, 3, figsize=(9, 3.2))
for a, method in zip(ax, ["layered", "exact", "previous"]):
    a.imshow(mi.imread("%s/iso-%s.png" % (png, method)))
    a.set_title(method.upper(), fontsize=8)
    a.axis("off")
fig.tight_layout()
fig.savefig("%s/isosurface.png" % out, dpi=72)

fig = plt.figure(figsize=(4, 4))
plt.imshow(mi.imread("%s/main-job.png" % png))
plt.axis("off")
fig.tight_layout()
fig.savefig("%s/main-job.png" % out, dpi=72)
print("wrote the sheets to", out)
