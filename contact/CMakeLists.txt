# rubble_contact -> core: cell list, neighbour list with skin, id-keyed contact history, the
# spring-dashpot-slider law and walls. Explicitly instantiated for every enabled execution space.
add_library(rubble_contact ContactSolver.cpp StiffnessAdvisor.cpp)
target_link_libraries(rubble_contact PUBLIC rubble_core)
rubble_project_warnings(rubble_contact)
