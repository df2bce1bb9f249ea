# The ParaView representation "PBVR" (built by the plugin, Plugin/CMakeLists.txt).
vtk_module_add_module(PBVR::Representation
  FORCE_STATIC
  CLASSES vtkPBVRRepresentation
  SOURCES vtkPBVRGather.cxx
  PRIVATE_HEADERS vtkPBVRGather.h)
