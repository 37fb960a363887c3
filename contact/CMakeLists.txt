# rubble_contact -> core: contact detection and forces, one room per concept, each explicitly
# instantiated for every enabled execution space (Backends.hpp):
#   CellList: hashed cells;  NeighbourList: pair slots (CSR + reverse CSR);  WallList: wall slots;
#   ContactHistoryStore: id-keyed history across rebuilds and checkpoints;  ContactGeometry and
#   SpringDashpotSlider: what a model sees and the first model;  ContactForces: the generic kernels,
#   templated on the model;  ContactSolver: runs them;  StiffnessAdvisor: k_N and dt from the load;
#   RigidMotionFit: the rebuild test with the pile's rigid motion factored out;  FlyerClearance: its
#   clearance for the spheres that left the pile.
add_library(rubble_contact CellList.cpp NeighbourList.cpp WallList.cpp ContactHistoryStore.cpp ContactSolver.cpp
            StiffnessAdvisor.cpp RigidMotionFit.cpp FlyerClearance.cpp)
target_link_libraries(rubble_contact PUBLIC rubble_core)
rubble_project_warnings(rubble_contact)
rubble_native_sources(ContactSolver.cpp) # the contact law in vector lanes (ContactLanes.hpp)
