# cmake --install: the library others link (docs/library.md). Headers of
# core/, frontend/ and filter/ under include/skidvio/, their static libraries
# under lib/, and a CMake package so that
#   find_package(skidvio REQUIRED)
#   target_link_libraries(app PRIVATE skidvio::filter)
# works from the installed tree (examples/estimator_api is built that way by
# the tests). Nothing installed depends on ROS or on tools/.
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)

set(_skidvio_modules core frontend filter)
foreach(_module ${_skidvio_modules})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/skidvio/${_module}
          FILES_MATCHING PATTERN "*.h")
  install(TARGETS skidvio_${_module} EXPORT skidvioTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endforeach()

set(_skidvio_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/skidvio)
install(EXPORT skidvioTargets NAMESPACE skidvio:: DESTINATION ${_skidvio_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/skidvioConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/skidvioConfig.cmake INSTALL_DESTINATION ${_skidvio_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/skidvioConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/skidvioConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/skidvioConfigVersion.cmake
        DESTINATION ${_skidvio_cmake_dir})
