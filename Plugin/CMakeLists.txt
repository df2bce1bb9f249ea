paraview_add_plugin(PBVR
  VERSION "0.1"
  MODULES PBVR::Filters PBVR::Rendering PBVR::Representation
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
    "${PROJECT_SOURCE_DIR}/Rendering/vtk.module"
    "${PROJECT_SOURCE_DIR}/Rendering/Representation/vtk.module"
  SERVER_MANAGER_XML
    "${PROJECT_SOURCE_DIR}/xml/PBVRLayeredSamplingFilter.xml"
    "${PROJECT_SOURCE_DIR}/xml/PBVRRepresentation.xml"
  XML_DOCUMENTATION OFF) # the help pages need Qt5 Help, which paraview-dev lacks
