"""vtp_check.py DIR — TAP checks of a run's ParaView frames (output.vtp)
against its frames.xyz, with Python's standard library only; then, where
VTK's Python module is installed (Debian: python3-vtk9), each frame read
by vtkXMLPolyDataReader. Used by tests/test-vtp.sh."""
import math
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tap import done, ok, skip  # noqa: E402

out = sys.argv[1]


def xyz_frames(path):
    """[(time, {id: (radius, pos, vel, omega)})] of an extended XYZ file."""
    frames = []
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                return frames
            count = int(line)
            comment = f.readline()
            t = float(comment.split("Time=")[1].split()[0])
            grains = {}
            for _ in range(count):
                v = f.readline().split()
                grains[int(v[0])] = [float(x) for x in v[1:]]
            frames.append((t, grains))


def array(piece, section, name):
    for a in piece.find(section).findall("DataArray"):
        if a.get("Name") == name:
            return a, [float(x) for x in (a.text or "").split()]
    raise KeyError("%s/%s" % (section, name))


pvd = ET.parse(os.path.join(out, "frames.pvd")).getroot()
sets = pvd.find("Collection").findall("DataSet")
xyz = xyz_frames(os.path.join(out, "frames.xyz"))
ok(pvd.get("type") == "Collection" and len(sets) == len(xyz) > 1,
   "frames.pvd is a VTK collection of as many frames as frames.xyz (%d, %d)" % (len(sets), len(xyz)))
ok(all(float(d.get("timestep")) == t for d, (t, _) in zip(sets, xyz)),
   "the collection's times are the XYZ frames' times")
with open(os.path.join(out, "manifest.txt")) as f:
    manifest = set(line.strip() for line in f if not line.startswith("#"))
files = [d.get("file") for d in sets]
ok("frames.pvd" in manifest and all(x in manifest for x in files),
   "the manifest names frames.pvd and every frame")

shape = values = contacts = lines = forces = True
total_lines = 0
for d, (t, grains) in zip(sets, xyz):
    root = ET.parse(os.path.join(out, d.get("file"))).getroot()
    piece = root.find("PolyData").find("Piece")
    npts = int(piece.get("NumberOfPoints"))
    nverts = int(piece.get("NumberOfVerts"))
    nlines = int(piece.get("NumberOfLines"))
    total_lines += nlines
    tv = root.find("PolyData").find("FieldData").find("DataArray")
    shape &= root.get("type") == "PolyData" and npts == nverts == len(grains) and float(tv.text) == t
    _, pos = array(piece, "Points", "position_cm")
    _, rad = array(piece, "PointData", "radius_cm")
    _, vel = array(piece, "PointData", "velocity_cm_s")
    _, omg = array(piece, "PointData", "angular_velocity_rad_s")
    _, cnt = array(piece, "PointData", "contacts")
    _, fn = array(piece, "CellData", "normal_force_dyn")
    _, vconn = array(piece.find("Verts"), ".", "connectivity")
    _, voff = array(piece.find("Verts"), ".", "offsets")
    _, lconn = array(piece.find("Lines"), ".", "connectivity")
    _, loff = array(piece.find("Lines"), ".", "offsets")
    shape &= (len(pos) == len(vel) == len(omg) == 3 * npts and len(rad) == len(cnt) == npts
              and vconn == list(range(npts)) and voff == list(range(1, npts + 1))
              and len(lconn) == 2 * nlines and loff == [2.0 * (k + 1) for k in range(nlines)]
              and len(fn) == nverts + nlines)
    # The same numbers as frames.xyz (both %.17g): grain k is point k.
    for k in range(npts):
        g = grains[k]
        values &= (rad[k] == g[0] and pos[3 * k:3 * k + 3] == g[1:4]
                   and vel[3 * k:3 * k + 3] == g[4:7] and omg[3 * k:3 * k + 3] == g[7:10])
    # A line joins two grains within contact reach (the JKR contact
    # breaks at an overlap of -delta_c, far below a radius: 1 % of r1 + r2
    # covers it); every line end counts a contact, walls add the rest.
    ends = [0] * npts
    for a, b in zip(lconn[0::2], lconn[1::2]):
        i, j = int(a), int(b)
        ends[i] += 1
        ends[j] += 1
        dist = math.dist(pos[3 * i:3 * i + 3], pos[3 * j:3 * j + 3])
        lines &= i != j and dist <= 1.01 * (rad[i] + rad[j])
    contacts &= all(c >= e for c, e in zip(cnt, ends))
    forces &= all(f == 0 for f in fn[:nverts]) and all(math.isfinite(f) for f in fn[nverts:])
ok(shape, "each frame is PolyData: a vertex a grain, lines of two points, cell data for every cell")
ok(values, "each frame's radius, position, velocity and angular velocity are frames.xyz's")
ok(lines and total_lines > 0, "%d contact lines, each between two grains within contact reach" % total_lines)
ok(contacts, "each grain's contact count holds its lines (walls add the rest)")
ok(forces, "normal force: 0 on the vertices, finite on the lines")

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError:
    skip("VTK reads every frame", "no VTK Python module (Debian: python3-vtk9)")
else:
    good = True
    for d, (t, grains) in zip(sets, xyz):
        r = vtkXMLPolyDataReader()
        r.SetFileName(os.path.join(out, d.get("file")))
        r.Update()
        p = r.GetOutput()
        pd = p.GetPointData()
        good &= (r.GetErrorCode() == 0 and p.GetNumberOfPoints() == len(grains)
                 and p.GetNumberOfVerts() == len(grains)
                 and all(pd.GetArray(a) is not None for a in
                         ("radius_cm", "velocity_cm_s", "angular_velocity_rad_s", "contacts"))
                 and p.GetCellData().GetArray("normal_force_dyn").GetNumberOfTuples() == p.GetNumberOfCells()
                 and abs(pd.GetArray("radius_cm").GetValue(0) - grains[0][0]) == 0)
    ok(good, "vtkXMLPolyDataReader reads every frame: its points, arrays and cells")
done()
