# vsgrasp-fault-campaign: kill -9 each process mid-grasp under procman.
add_library(vsgrasp_fault_campaign src/fault_trial.cpp src/fault_report.cpp)
target_include_directories(vsgrasp_fault_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_fault_campaign PUBLIC vsgrasp_trials bot_procman_lcmtypes PRIVATE vsgrasp_lcm vsgrasp_base vsgrasp_process vsgrasp_report)

add_executable(vsgrasp-fault-campaign main.cpp)
target_link_libraries(vsgrasp-fault-campaign PRIVATE vsgrasp_fault_campaign vsgrasp_lcm vsgrasp_process CLI11::CLI11)
# the processes it runs
add_dependencies(vsgrasp-fault-campaign vsgrasp-procman vsgrasp-grasp vsgrasp-sim vsgrasp-servo
                 vsgrasp-hand-tracker vsgrasp-object-tracker)
