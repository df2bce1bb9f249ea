# The ParaView representation "PBVR", and the domain that defaults the PBVR
# filter's transfer functions to its array's (built by the plugin, Plugin/CMakeLists.txt).
vtk_module_add_module(PBVR::Representation
  FORCE_STATIC
  CLASSES vtkPBVRRepresentation vtkSMPBVRTransferFunctionDomain
  SOURCES vtkPBVRRepresentationSampling.cxx vtkPBVRRepresentationRefine.cxx vtkPBVRRepresentationSteps.cxx vtkPBVRStepCache.cxx vtkPBVRGather.cxx vtkPBVRParallelChoice.cxx vtkPBVRViewSampling.cxx
  PRIVATE_HEADERS vtkPBVRGather.h vtkPBVRParallelChoice.h vtkPBVRViewSampling.h vtkPBVRStepCache.h)
vtk_module_link(PBVR::Representation PRIVATE pbvr_core)
