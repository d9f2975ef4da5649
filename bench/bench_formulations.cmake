# bench_formulations times one step of every formulation on the linkages, with the models
# linked in directly (no plugin loading), so only the engine is measured.
target_link_libraries(${MBOBS_BENCH_TARGET} PRIVATE mbobs_model_fourbar)
if(TARGET mbobs_model_fivebar)
  target_link_libraries(${MBOBS_BENCH_TARGET} PRIVATE mbobs_model_fivebar)
  target_compile_definitions(${MBOBS_BENCH_TARGET} PRIVATE MBOBS_BENCH_HAVE_FIVEBAR=1)
endif()
