# The VTK module of the particle mapper (built by the plugin, Plugin/CMakeLists.txt).
vtk_module_add_module(PBVR::Rendering
  FORCE_STATIC
  CLASSES vtkPBVRParticleMapper
  PRIVATE_HEADERS vtkPBVRParticleShaders.h)
