"""Run by pvpython (tests/paraview/check.py): opens an .xdmf with ParaView's
XDMF readers and prints, per reader and time step, the points and cells it
sees, one line each: READER TIME POINTS CELLS.

usage: pvpython read_xdmf.py /absolute/path/file.xdmf
"""
import sys

from paraview import servermanager as sm
from paraview import simple as ps

PATH = sys.argv[1]
# the legacy "Xdmf Reader" and the two XDMF3 readers (temporal and spatial
# collections), under the names of ParaView 5.11's Python module
READERS = (("XDMFReader", lambda: ps.XDMFReader(FileNames=[PATH])),
           ("Xdmf3ReaderT", lambda: ps.Xdmf3ReaderT(FileName=[PATH])),
           ("Xdmf3ReaderS", lambda: ps.Xdmf3ReaderS(FileName=[PATH])))

for name, make in READERS:
    if not hasattr(ps, name):
        print("MISSING", name)
        continue
    reader = make()
    for t in reader.TimestepValues:
        reader.UpdatePipeline(t)
        data = sm.Fetch(reader)
        print("COUNT", name, repr(t), data.GetNumberOfPoints(), data.GetNumberOfCells())
    ps.Delete(reader)
