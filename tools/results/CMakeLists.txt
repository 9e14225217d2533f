# vsgrasp-results: docs/results.md from its template and the campaign folders
# (tools/results/README.md). results.sh runs the campaigns.
add_library(vsgrasp_results
  src/paper_figures.cpp
  src/campaign.cpp
  src/sections.cpp
  src/disturbance_section.cpp
  src/markerless_section.cpp
  src/figure_plots.cpp
  src/results_page.cpp)
target_include_directories(vsgrasp_results PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_results PUBLIC vsgrasp_trials vsgrasp_report vsgrasp_lcmtypes PRIVATE fmt::fmt)

add_executable(vsgrasp-results src/main.cpp)
target_link_libraries(vsgrasp-results PRIVATE vsgrasp_results CLI11::CLI11)
