# The sampling methods in both XML files come from the core's one table
# (Filters/Core/pbvr_method.h): an Entry for each method ParaView offers, and
# @SYMBOL@ for each method's number.
file(READ "${PROJECT_SOURCE_DIR}/Filters/Core/pbvr_method.h" pbvr_method_header)
string(REGEX MATCHALL "X\\(PBVR_[A-Z_]+, [0-9]+, \"[^\"]*\", \"[^\"]*\", [01]\\)" pbvr_method_rows "${pbvr_method_header}")
set(entries "")
foreach(row IN LISTS pbvr_method_rows)
  if(NOT row MATCHES "X\\((PBVR_[A-Z_]+), ([0-9]+), \"[^\"]*\", \"([^\"]*)\", ([01])\\)")
    message(FATAL_ERROR "pbvr_method.h: cannot read the table's row '${row}'")
  endif()
  set(${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  if(CMAKE_MATCH_4)
    list(APPEND entries "          <Entry value=\"${CMAKE_MATCH_2}\" text=\"${CMAKE_MATCH_3}\"/>")
  endif()
endforeach()
list(JOIN entries "\n" PBVR_SAMPLING_METHOD_ENTRIES)
# PBVR beside Volume in each of ParaView's representations that has one.
set(pbvr_volume_xml "${PROJECT_SOURCE_DIR}/xml/PBVRVolumeExtension.xml.in")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${pbvr_volume_xml}")
file(READ "${pbvr_volume_xml}" pbvr_volume_extension)
string(FIND "${pbvr_volume_extension}" "-->\n" pbvr_comment_end) # the file's opening comment
math(EXPR pbvr_comment_end "${pbvr_comment_end} + 4")
string(SUBSTRING "${pbvr_volume_extension}" ${pbvr_comment_end} -1 pbvr_volume_extension)
set(PBVR_VOLUME_EXTENSIONS "")
# Volume's separate opacity array is exposed by ParaView on unstructured
# grids and image data; on structured grids PBVR exposes its own.
foreach(PBVR_VOLUME_REPRESENTATION IN ITEMS
    UnstructuredGridRepresentation UniformGridRepresentation StructuredGridRepresentation)
  set(PBVR_OPACITY_ARRAY_EXPOSED "")
  if(PBVR_VOLUME_REPRESENTATION STREQUAL "StructuredGridRepresentation")
    foreach(name IN ITEMS UseSeparateOpacityArray OpacityArrayName OpacityComponent)
      string(APPEND PBVR_OPACITY_ARRAY_EXPOSED "          <Property name=\"${name}\" panel_visibility=\"advanced\"/>\n")
    endforeach()
  endif()
  string(CONFIGURE "${pbvr_volume_extension}" extension @ONLY)
  string(APPEND PBVR_VOLUME_EXTENSIONS "${extension}")
endforeach()
foreach(xml IN ITEMS PBVRLayeredSamplingFilter PBVRRepresentation)
  configure_file("${PROJECT_SOURCE_DIR}/xml/${xml}.xml.in" "${CMAKE_CURRENT_BINARY_DIR}/${xml}.xml" @ONLY)
endforeach()

# The GUI's part: the refinement in ParaView's progress bar, where ParaView's
# Qt components (and Qt's development files) are there.
set(pbvr_ui_interfaces)
set(pbvr_ui_sources)
if(ParaView_pqComponents_FOUND)
  paraview_plugin_add_auto_start(
    CLASS_NAME pqPBVRRefinementProgress
    STARTUP onStartup
    SHUTDOWN onShutdown
    INTERFACES pbvr_ui_interfaces
    SOURCES pbvr_ui_sources)
  list(APPEND pbvr_ui_sources pqPBVRRefinementProgress.cxx pqPBVRRefinementProgress.h)
endif()

paraview_add_plugin(PBVR
  VERSION "0.1"
  UI_INTERFACES ${pbvr_ui_interfaces}
  SOURCES ${pbvr_ui_sources}
  MODULES PBVR::Filters PBVR::Rendering PBVR::Representation
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
    "${PROJECT_SOURCE_DIR}/Rendering/vtk.module"
    "${PROJECT_SOURCE_DIR}/Rendering/Representation/vtk.module"
  SERVER_MANAGER_XML
    "${CMAKE_CURRENT_BINARY_DIR}/PBVRLayeredSamplingFilter.xml"
    "${CMAKE_CURRENT_BINARY_DIR}/PBVRRepresentation.xml"
  XML_DOCUMENTATION OFF) # the help pages need Qt5 Help, which paraview-dev lacks
