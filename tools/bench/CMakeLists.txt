add_executable(vsgrasp-hand-bench hand_bench.cpp)
target_link_libraries(vsgrasp-hand-bench PRIVATE vsgrasp_hand_tracker vsgrasp_sim_app CLI11::CLI11)
target_compile_definitions(vsgrasp-hand-bench PRIVATE VSGRASP_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
