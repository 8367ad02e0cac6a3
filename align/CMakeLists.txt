add_library(inswb_align src/coarse.cpp src/disturbance.cpp src/evaluation.cpp src/feasibility.cpp src/fine.cpp src/inertial_coarse.cpp src/median_network.cpp src/model.cpp src/noise_estimate.cpp src/pipeline.cpp src/preprocess.cpp src/static_alignment.cpp)
add_library(inswb::align ALIAS inswb_align)
target_include_directories(inswb_align PUBLIC include PRIVATE src)
target_link_libraries(inswb_align PUBLIC inswb::devices Eigen3::Eigen PRIVATE inswb_warnings)   # never Ceres
if(INSWB_VECTOR_DISPATCH AND NOT INSWB_NATIVE)
  target_compile_definitions(inswb_align PRIVATE INSWB_VECTOR_DISPATCH)
endif()
# -Wno-psabi: the 8-lane vectors never cross a non-inlined call of the baseline clone.
set_source_files_properties(src/median_network.cpp PROPERTIES COMPILE_OPTIONS "-Wno-psabi")
