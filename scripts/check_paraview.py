"""Reads sdeu's CGNS files with ParaView's own CGNS reader and prints, per
FlowSolution (one block each: the reader's "Create Each Solution As Block"),
the cell count and the range of Density and CoefPressure, so that what
ParaView shows can be compared with sdeu's CSV and JSON output.

  pvpython scripts/check_paraview.py OUT/steady.cgns OUT/lfd.cgns

ParaView is not needed by sdeu (Debian: apt-get install paraview); a file
ParaView cannot read gives a non-zero exit."""
import sys

from paraview.simple import OpenDataFile, UpdatePipeline, servermanager

FIELDS = ("Density", "CoefPressure")
status = 0
for path in sys.argv[1:]:
    reader = OpenDataFile(path)
    if reader is None:
        print("%s: ParaView has no reader for it" % path)
        status = 1
        continue
    reader.UpdatePipelineInformation()
    reader.CellArrayStatus = list(reader.GetProperty("CellArrayInfo"))[::2]
    reader.CreateEachSolutionAsBlock = 1
    UpdatePipeline(proxy=reader)
    data = servermanager.Fetch(reader)
    it = data.NewIterator()
    it.InitTraversal()
    blocks = 0
    while not it.IsDoneWithTraversal():
        block, meta = it.GetCurrentDataObject(), it.GetCurrentMetaData()
        name = meta.Get(data.NAME()) if meta else "?"
        cd = block.GetCellData()
        ranges = ["%s [%.6g, %.6g]" % ((cd.GetArrayName(i),) + cd.GetArray(i).GetRange())
                  for i in range(cd.GetNumberOfArrays()) if cd.GetArrayName(i) in FIELDS]
        print("%s: %s, %d cells, %s" % (path, name, block.GetNumberOfCells(), ", ".join(ranges) or "no fields"))
        blocks += 1
        it.GoToNextItem()
    if blocks == 0:
        print("%s: no blocks read" % path)
        status = 1
sys.exit(status)
