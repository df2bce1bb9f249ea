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
