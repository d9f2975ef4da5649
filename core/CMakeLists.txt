# The core library: interfaces, the multibody engine and the plugin registry. Shared, so
# that every plugin links the one copy of the interfaces' typeinfo and of the error types.
file(GLOB MBOBS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mbobs_core SHARED ${MBOBS_CORE_SOURCES})
add_library(mbobs::core ALIAS mbobs_core)
target_include_directories(mbobs_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mbobs_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE mbobs_warnings Boost::headers Boost::filesystem SuiteSparse::CHOLMOD SuiteSparse::KLU
          ${CMAKE_DL_LIBS})
target_compile_definitions(mbobs_core PRIVATE
  MBOBS_BUILD_PLUGIN_DIR="${MBOBS_PLUGIN_OUTPUT_DIR}"
  MBOBS_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${MBOBS_PLUGIN_INSTALL_DIR}")
set_target_properties(mbobs_core PROPERTIES OUTPUT_NAME mbobs EXPORT_NAME core VERSION ${PROJECT_VERSION})
# With MBOBS_UNITY_BUILD these two compile on their own: a class of theirs has a member whose
# type is in the file's anonymous namespace, which gcc rejects (-Werror=subobject-linkage) only
# when the file is included, as every file of a unity batch is.
set_source_files_properties(src/csv_table.cpp src/registry.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# Installed: the library, its headers, the plugin author's header and CMake helper, and a
# CMake package so an out-of-tree plugin can do find_package(mbobs CONFIG) + mbobs_add_plugin().
install(TARGETS mbobs_core EXPORT mbobsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/mbobs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/plugins/include/mbobs/export_plugin.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mbobs)
set(MBOBS_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mbobs)
install(EXPORT mbobsTargets NAMESPACE mbobs:: DESTINATION ${MBOBS_CMAKE_INSTALL_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mbobsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mbobsConfig.cmake INSTALL_DESTINATION ${MBOBS_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mbobsConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mbobsConfig.cmake ${PROJECT_BINARY_DIR}/mbobsConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/plugins/cmake/mbobsPlugin.cmake DESTINATION ${MBOBS_CMAKE_INSTALL_DIR})
