# Child processes (fork and exec, a process group each, output to a log file
# or a pipe, stop with a grace period), shell quoting of command lines and the
# command line as typed from the working folder (for reports): the
# standard library and POSIX only.
add_library(vsgrasp_process src/child_process.cpp src/shell_quote.cpp src/command_as_typed.cpp)
target_include_directories(vsgrasp_process PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
