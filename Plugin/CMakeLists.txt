paraview_add_plugin(PBVR
  VERSION "0.1"
  MODULES PBVR::Filters
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML "${PROJECT_SOURCE_DIR}/xml/PBVRLayeredSamplingFilter.xml"
  XML_DOCUMENTATION OFF) # the help pages need Qt5 Help, which paraview-dev lacks
