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
  PRIVATE mbobs_warnings Boost::headers Boost::filesystem ${CMAKE_DL_LIBS})
target_compile_definitions(mbobs_core PRIVATE
  MBOBS_BUILD_PLUGIN_DIR="${MBOBS_PLUGIN_OUTPUT_DIR}"
  MBOBS_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${MBOBS_PLUGIN_INSTALL_DIR}")
set_target_properties(mbobs_core PROPERTIES OUTPUT_NAME mbobs VERSION ${PROJECT_VERSION})
