add_executable(vsgrasp-make-box-model main.cpp)
target_link_libraries(vsgrasp-make-box-model PRIVATE CLI11::CLI11 ${OpenCV_LIBS})
target_include_directories(vsgrasp-make-box-model SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
