# The ParaView representation "PBVR", and the domain that defaults the PBVR
# filter's transfer functions to its array's (built by the plugin, Plugin/CMakeLists.txt).
vtk_module_add_module(PBVR::Representation
  FORCE_STATIC
  CLASSES vtkPBVRRepresentation vtkSMPBVRTransferFunctionDomain
  SOURCES vtkPBVRGather.cxx vtkPBVRParallelChoice.cxx
  PRIVATE_HEADERS vtkPBVRGather.h vtkPBVRLeaves.h vtkPBVRParallelChoice.h)
