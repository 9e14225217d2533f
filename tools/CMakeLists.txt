add_subdirectory(make_box_model)
add_subdirectory(bench)
