# rubble_tree -> core: self-gravity. Direct summation (header templates: the oracle) and the linear
# octree with quadrupoles and a Barnes-Hut walk (explicitly instantiated per execution space).
add_library(rubble_tree TreeGravity.cpp)
target_link_libraries(rubble_tree PUBLIC rubble_core)
rubble_project_warnings(rubble_tree)
rubble_native_sources(TreeGravity.cpp) # the walk's vector loops (the top-level CMakeLists.txt)
