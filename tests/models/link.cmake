target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE mbobs_model_fourbar)
if(TARGET mbobs_model_fivebar)
  target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE mbobs_model_fivebar)
endif()
