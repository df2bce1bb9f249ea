# The VTK module of the filter (built by the plugin, Plugin/CMakeLists.txt).
vtk_module_add_module(PBVR::Filters
  FORCE_STATIC
  CLASSES vtkPBVRLayeredSamplingFilter)
vtk_module_link(PBVR::Filters PRIVATE pbvr_core)
