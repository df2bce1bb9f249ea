# The VTK module of the particle mapper (built by the plugin, Plugin/CMakeLists.txt).
vtk_module_add_module(PBVR::Rendering
  FORCE_STATIC
  CLASSES vtkPBVRParticleMapper
  SOURCES vtkPBVRParticleBlocks.cxx vtkPBVRParticleMapperCPU.cxx vtkPBVRParticleMapperFrame.cxx vtkPBVRParticleMapperRefine.cxx
    vtkPBVRParticleMapperGL.cxx vtkPBVRPassCompositor.cxx
  HEADERS vtkPBVRLeaves.h
  PRIVATE_HEADERS vtkPBVRPassCompositor.h vtkPBVRParticleShaders.h vtkPBVRParticleBlocks.h vtkPBVRParticleMapperInternals.h)
vtk_module_link(PBVR::Rendering PRIVATE pbvr_splat)
