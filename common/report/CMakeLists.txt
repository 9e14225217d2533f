# The figures of the benchmarks and campaigns (percentile, rounding, table
# text with {fmt}) and their JSON documents (nlohmann-json).
add_library(vsgrasp_report src/figures.cpp src/json_report.cpp)
target_include_directories(vsgrasp_report PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_report PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
