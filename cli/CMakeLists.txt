# The mbobs command-line program. It knows no concrete model, sensor or filter: it finds
# them through the plugin registry.
file(GLOB MBOBS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(MBOBS_CLI_SOURCES)
  add_executable(mbobs ${MBOBS_CLI_SOURCES})
  target_link_libraries(mbobs PRIVATE mbobs_core mbobs_runner mbobs_warnings CLI11::CLI11)
  target_compile_definitions(mbobs PRIVATE MBOBS_VERSION="${PROJECT_VERSION}")
  set_target_properties(mbobs PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS mbobs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
