# skidvio_module(NAME <name> DEPS <targets...>)
#
# One library per top-level module (core, frontend, filter). Sources are the
# module's *.cpp files, found with CONFIGURE_DEPENDS so that adding a file
# needs no edit here (see docs/build.md). A module without sources yet is an
# INTERFACE library so that its dependants still link.
function(skidvio_module)
  cmake_parse_arguments(M "" "NAME" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(target skidvio_${M_NAME})
  # Headers are included as "core/x.h": from the source tree when building,
  # from <prefix>/include/skidvio when installed (cmake/SkidvioInstall.cmake).
  set(includes $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/skidvio>)
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${includes})
    target_link_libraries(${target} PUBLIC ${M_DEPS})
    skidvio_warnings(${target})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${includes})
    target_link_libraries(${target} INTERFACE ${M_DEPS})
  endif()
  # skidvio::core in the tree and, through EXPORT_NAME, for find_package(skidvio).
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${M_NAME})
  add_library(skidvio::${M_NAME} ALIAS ${target})
endfunction()

# Warnings apply to our own code only; third-party headers come in through
# imported targets and are treated as system headers.
function(skidvio_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

# skidvio_find_system(<prefix> HEADERS <header>... LIBRARIES <lib>...)
#
# Finds Debian-installed headers and libraries one by one (the ROS1 -dev
# packages ship catkin configs that need a ROS workspace). Sets
# <prefix>_LIBRARIES (full paths) and <prefix>_MISSING (what was not found)
# in the caller's scope.
function(skidvio_find_system prefix)
  cmake_parse_arguments(F "" "" "HEADERS;LIBRARIES" ${ARGN})
  set(missing "")
  foreach(header ${F_HEADERS})
    string(MAKE_C_IDENTIFIER "${prefix}_HDR_${header}" var)
    find_path(${var} ${header})
    if(NOT ${var})
      list(APPEND missing ${header})
    endif()
  endforeach()
  set(libraries "")
  foreach(lib ${F_LIBRARIES})
    string(MAKE_C_IDENTIFIER "${prefix}_LIB_${lib}" var)
    find_library(${var} ${lib})
    if(${var})
      list(APPEND libraries ${${var}})
    else()
      list(APPEND missing lib${lib})
    endif()
  endforeach()
  set(${prefix}_LIBRARIES ${libraries} PARENT_SCOPE)
  set(${prefix}_MISSING ${missing} PARENT_SCOPE)
endfunction()
