add_executable(vsgrasp-hand-bench hand_bench.cpp)
target_link_libraries(vsgrasp-hand-bench PRIVATE vsgrasp_hand_tracker vsgrasp_sim_app CLI11::CLI11)
target_compile_definitions(vsgrasp-hand-bench PRIVATE VSGRASP_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
add_executable(vsgrasp-object-bench object_bench.cpp)
target_link_libraries(vsgrasp-object-bench PRIVATE vsgrasp_object_tracker vsgrasp_sim_app CLI11::CLI11)
target_compile_definitions(vsgrasp-object-bench PRIVATE VSGRASP_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
# The hand tracker against wrong poses on renders of its own (not the simulator's).
add_library(vsgrasp_plate_renderer STATIC plate_renderer.cpp)
target_include_directories(vsgrasp_plate_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vsgrasp_plate_renderer PUBLIC vsgrasp_common ${OpenCV_LIBS} ${VISP_LIBRARIES})
add_executable(vsgrasp-hand-robustness-bench hand_robustness_bench.cpp)
target_link_libraries(vsgrasp-hand-robustness-bench PRIVATE vsgrasp_plate_renderer vsgrasp_hand_tracker CLI11::CLI11 Threads::Threads)
target_compile_definitions(vsgrasp-hand-robustness-bench PRIVATE VSGRASP_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")

# Two network namespaces joined by a veth (the two-hosts test and the load bench).
add_library(vsgrasp_netns_pair STATIC netns_pair.cpp)
target_include_directories(vsgrasp_netns_pair PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(vsgrasp-lcm-load-bench lcm_load_bench.cpp)
target_link_libraries(vsgrasp-lcm-load-bench PRIVATE vsgrasp_common vsgrasp_netns_pair CLI11::CLI11)
