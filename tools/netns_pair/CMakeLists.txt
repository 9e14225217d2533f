# Two network namespaces joined by a veth (the two-hosts test and the LCM load bench).
add_library(vsgrasp_netns_pair STATIC src/netns_pair.cpp)
target_include_directories(vsgrasp_netns_pair PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_netns_pair PRIVATE vsgrasp_process)
