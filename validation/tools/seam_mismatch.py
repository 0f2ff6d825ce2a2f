#!/usr/bin/env /usr/bin/python3
"""How far the two axial faces of a periodic deformable slice part: for each liner-surface frame
of a coupled run (liner_frames/liner_surface_NNNNN.vtp, shell frame), the distance between the
motion of each surface vertex at z = 0 and that of its partner at z = L (the same place in a
periodic mill), against the largest motion mid-slice.

    validation/tools/seam_mismatch.py OUTPUT_DIRECTORY [every]

Needs the run's frames (Output/Frame interval > 0) and VTK, NumPy and SciPy for /usr/bin/python3.
"""
import glob
import os
import sys

import numpy as np
import vtk
from scipy.spatial import cKDTree
from vtk.util.numpy_support import vtk_to_numpy


def points(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    return vtk_to_numpy(reader.GetOutput().GetPoints().GetData()).astype(float)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    files = sorted(glob.glob(os.path.join(sys.argv[1], "liner_frames", "liner_surface_*.vtp")))
    if len(files) < 2:
        sys.exit("no liner-surface frames under " + sys.argv[1] + "/liner_frames")
    every = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    x0 = points(files[0])
    length = x0[:, 2].max()
    front = np.where(np.abs(x0[:, 2]) < 1e-6)[0]
    back = np.where(np.abs(x0[:, 2] - length) < 1e-6)[0]
    middle = np.where(np.abs(x0[:, 2] - 0.5 * length) < 0.25 * length)[0]
    _, nearest = cKDTree(x0[back][:, :2]).query(x0[front][:, :2])
    partner = back[nearest]
    print("frame, largest motion mid-slice [mm], seam parting: largest, mean [mm]")
    for path in files[1::every]:
        u = points(path) - x0
        parting = np.linalg.norm(u[front] - u[partner], axis=1)
        print("%s  %.2f  %.2f  %.2f" % (os.path.basename(path),
                                        1e3 * np.linalg.norm(u[middle], axis=1).max(),
                                        1e3 * parting.max(), 1e3 * parting.mean()))


if __name__ == "__main__":
    main()
