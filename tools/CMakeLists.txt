add_subdirectory(make_box_model)
add_subdirectory(learn_box)
add_subdirectory(bench)
