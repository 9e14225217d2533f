add_executable(vsgrasp-learn-box main.cpp)
target_link_libraries(vsgrasp-learn-box PRIVATE vsgrasp_object_tracker vsgrasp_sim_app CLI11::CLI11)
target_compile_definitions(vsgrasp-learn-box PRIVATE VSGRASP_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
