# rubble_analysis -> core, tree: host-side diagnostics. The only place Eigen and Voro++ appear.
add_library(rubble_analysis PrincipalAxes.cpp)
target_link_libraries(rubble_analysis PUBLIC rubble_core rubble_tree PRIVATE Eigen3::Eigen)
target_include_directories(rubble_analysis SYSTEM PRIVATE ${VORO_INCLUDE_DIR})
rubble_project_warnings(rubble_analysis)
