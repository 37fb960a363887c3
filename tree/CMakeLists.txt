# rubble_tree -> core: self-gravity. Direct summation (header templates: the oracle) and the linear
# octree with quadrupoles and a Barnes-Hut walk (explicitly instantiated per execution space).
add_library(rubble_tree TreeGravity.cpp)
target_link_libraries(rubble_tree PUBLIC rubble_core)
rubble_project_warnings(rubble_tree)
if(RUBBLE_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT Kokkos_ENABLE_CUDA)
  # The walk's vector loops (see the top-level CMakeLists.txt for why only here).
  set_source_files_properties(TreeGravity.cpp PROPERTIES COMPILE_OPTIONS -march=native)
endif()
