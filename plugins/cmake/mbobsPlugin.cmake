# mbobs_add_plugin(<target> SOURCES <files...> [LIBRARIES <targets...>])
#
# Builds a plugin shared library with the flags the host expects: hidden visibility (only the
# mbobs_plugin entry point is exported), linked against the shared core library, an RPATH that
# finds that library from the build and the install trees, and output into the folder the
# registry searches (lib/mbobs/plugins).
function(mbobs_add_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET mbobs_core)
    target_link_libraries(${target} PRIVATE mbobs_core)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/include)
  else()
    target_link_libraries(${target} PRIVATE mbobs::core)
  endif()
  if(TARGET mbobs_warnings)
    target_link_libraries(${target} PRIVATE mbobs_warnings)
  endif()
  target_link_libraries(${target} PRIVATE Boost::headers ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN/../..;$ORIGIN"
    INSTALL_RPATH "$ORIGIN/../..")
  if(DEFINED MBOBS_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MBOBS_PLUGIN_OUTPUT_DIR})
  endif()
  if(DEFINED MBOBS_PLUGIN_INSTALL_DIR)
    install(TARGETS ${target} LIBRARY DESTINATION ${MBOBS_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
