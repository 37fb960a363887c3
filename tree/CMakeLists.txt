# rubble_tree -> core: self-gravity (direct summation now; the linear octree comes with its issue).
add_library(rubble_tree INTERFACE)
target_link_libraries(rubble_tree INTERFACE rubble_core)
