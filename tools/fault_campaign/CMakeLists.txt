# vsgrasp-fault-campaign: kill -9 each process mid-grasp under procman.
add_library(vsgrasp_fault_campaign src/fault_trial.cpp src/fault_report.cpp)
target_include_directories(vsgrasp_fault_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_fault_campaign PUBLIC vsgrasp_trials bot_procman_lcmtypes PRIVATE vsgrasp_lcm vsgrasp_base)

add_executable(vsgrasp-fault-campaign main.cpp)
target_link_libraries(vsgrasp-fault-campaign PRIVATE vsgrasp_fault_campaign vsgrasp_lcm CLI11::CLI11)
target_compile_definitions(vsgrasp-fault-campaign PRIVATE
  VSGRASP_FC_BIN_DIR="${CMAKE_BINARY_DIR}/bin" VSGRASP_FC_MODELS_DIR="${CMAKE_SOURCE_DIR}/models"
  VSGRASP_FC_PROCMAN_CFG="${CMAKE_SOURCE_DIR}/procman.cfg")
# the processes it runs
add_dependencies(vsgrasp-fault-campaign vsgrasp-procman vsgrasp-grasp vsgrasp-sim vsgrasp-servo
                 vsgrasp-hand-tracker vsgrasp-object-tracker)
