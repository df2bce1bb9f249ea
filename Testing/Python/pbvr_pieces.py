"""Writes a VTK XML unstructured grid as a .pvtu of N pieces (cells split by
vtkExtractUnstructuredGridPiece), for the MPI tests."""
from vtkmodules.vtkFiltersParallel import vtkExtractUnstructuredGridPiece
from vtkmodules.vtkIOParallelXML import vtkXMLPUnstructuredGridWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader


def write_pieces(vtu, pvtu, pieces):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(vtu)
    split = vtkExtractUnstructuredGridPiece()
    split.SetInputConnection(reader.GetOutputPort())
    writer = vtkXMLPUnstructuredGridWriter()
    writer.SetInputConnection(split.GetOutputPort())
    writer.SetFileName(pvtu)
    writer.SetNumberOfPieces(pieces)
    writer.SetStartPiece(0)
    writer.SetEndPiece(pieces - 1)
    writer.Write()
    return pvtu


def partitions(grid, count):
    """A grid's cells in `count` runs of consecutive ids, each a grid of its
    own (vtkExtractCells: only the points its cells use)."""
    from vtkmodules.vtkCommonCore import vtkIdList
    from vtkmodules.vtkFiltersCore import vtkExtractCells
    n = grid.GetNumberOfCells()
    parts = []
    for k in range(count):
        ids = vtkIdList()
        for c in range(k * n // count, (k + 1) * n // count):
            ids.InsertNextId(c)
        extract = vtkExtractCells()
        extract.SetInputData(grid)
        extract.SetCellList(ids)
        extract.Update()
        parts.append(extract.GetOutput())
    return parts


def write_collection(vtu, vtpc, datasets, per_dataset):
    """Writes a .vtu's grid as a .vtpc (vtkXMLPartitionedDataSetCollectionWriter):
    `datasets` partitioned datasets of `per_dataset` partitions each, the
    cells in order."""
    from vtkmodules.vtkCommonDataModel import vtkPartitionedDataSetCollection
    from vtkmodules.vtkIOParallelXML import vtkXMLPartitionedDataSetCollectionWriter
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(vtu)
    reader.Update()
    collection = vtkPartitionedDataSetCollection()
    for i, part in enumerate(partitions(reader.GetOutput(), datasets * per_dataset)):
        collection.SetPartition(i // per_dataset, i % per_dataset, part)
    writer = vtkXMLPartitionedDataSetCollectionWriter()
    writer.SetInputData(collection)
    writer.SetFileName(vtpc)
    if not writer.Write():
        raise RuntimeError("cannot write " + vtpc)
    return vtpc
