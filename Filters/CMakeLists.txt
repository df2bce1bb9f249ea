# The VTK module of the filter (built by the plugin, Plugin/CMakeLists.txt):
# the filter orchestrates; the kept mesh, higher-order cells as linear tets,
# the scene's plan and the particles' output are one idea each; vtkPBVRParticleFields.h is the particles'
# contract, read by the rendering modules too.
vtk_module_add_module(PBVR::Filters
  FORCE_STATIC
  CLASSES vtkPBVRSamplingFilter
  SOURCES vtkPBVRSamplingArrays.cxx vtkPBVRSamplingFilterPasses.cxx vtkPBVRKeptMesh.cxx
          vtkPBVRKeptMeshStructure.cxx vtkPBVRHigherOrderCells.cxx vtkPBVRScenePlan.cxx vtkPBVRParticleOutput.cxx
  HEADERS vtkPBVRParticleFields.h vtkPBVRColorTable.h
  PRIVATE_HEADERS vtkPBVRKeptMesh.h vtkPBVRKeptMeshStructure.h vtkPBVRHigherOrderCells.h vtkPBVRScenePlan.h vtkPBVRParticleOutput.h)
# Public: the filter's header names the methods of the core's table.
vtk_module_link(PBVR::Filters PUBLIC pbvr_core)
