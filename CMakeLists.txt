cmake_minimum_required(VERSION 3.16)
project(PBVR VERSION 0.1 LANGUAGES C CXX)

# The sampling core (C11, OpenMP) builds and tests on its own; the ParaView
# plugin and everything that reads VTK files need ParaView 5.11.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(OpenMP REQUIRED COMPONENTS C)

option(PBVR_USE_PARAVIEW "Build the parts that need ParaView (VTK file reading, the plugin)" ON)
option(PBVR_SANITIZE "Build the core and its tests with AddressSanitizer and UBSan" OFF)
if(PBVR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PBVR_USE_PARAVIEW)
  # ParaView's Python wrapping refers to Python3::Module: find it first.
  find_package(Python3 QUIET COMPONENTS Interpreter Development)
  # pqComponents (Qt's development files) gives the GUI's progress bar
  # its refinement; without it the plugin builds without that part.
  find_package(ParaView 5.11 QUIET COMPONENTS RemotingViews OPTIONAL_COMPONENTS pqComponents)
  if(ParaView_pqComponents_FOUND)
    # The GUI's libraries name third-party targets (HDF5, Boost, ...) in
    # their link interfaces that only a build asking for those modules
    # finds; the plugin never calls them (the shared libraries bring their
    # own), so a missing one stands in as an empty target.
    get_property(pbvr_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
    foreach(target IN LISTS pbvr_imported)
      get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
      foreach(link IN LISTS links)
        if(link MATCHES "^[A-Za-z0-9_]+::[A-Za-z0-9_]+$" AND NOT TARGET ${link})
          add_library(${link} INTERFACE IMPORTED)
        endif()
      endforeach()
    endforeach()
  endif()
  if(ParaView_FOUND)
    message(STATUS "PBVR: ParaView ${ParaView_VERSION} found (its GUI's components: ${ParaView_pqComponents_FOUND})")
  else()
    message(STATUS "PBVR: ParaView not found; building the core, its tests and the benchmark without VTK input")
  endif()
endif()

enable_testing()
add_subdirectory(Filters/Core)
add_subdirectory(Rendering/Core)
if(ParaView_FOUND)
  include(GNUInstallDirs)
  set(BUILD_SHARED_LIBS ON) # the plugin is a shared library that ParaView loads
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    ENABLE_BY_DEFAULT ON
    PROVIDES_PLUGINS pbvr_plugins
    REQUIRES_MODULES pbvr_required_modules)
  paraview_plugin_build(
    LIBRARY_SUBDIRECTORY "paraview-plugins"
    PLUGINS ${pbvr_plugins})
endif()
add_subdirectory(Testing)
