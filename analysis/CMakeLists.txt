# rubble_analysis -> core: host-side geometry and diagnostics. The only place Eigen and Voro++ appear.
#   PrincipalAxes: shape of a particle system;  ShapeModel/ShapeIO: meshes, mass properties, readers;
#   MeshIntegrity: one surface, not passing through itself (components, crossing facets);
#   MeshDistance: signed distance and point-inside;  DidymosModel: the embedded default shape;
#   PolyhedronGravity, SurfaceSlopes: exact gravity of a shape and its slopes (Fig. 2);
#   BodyFrame: rigid-body state from sums; VoronoiCells (Voro++): cells bounded by the shape, eta_B;
#   GranularStress: particle and RVE stress, principal values, mobilized friction angle.
add_library(rubble_analysis PrincipalAxes.cpp ShapeModel.cpp MeshIntegrity.cpp ShapeIO.cpp MeshDistance.cpp DidymosModel.cpp
            PolyhedronGravity.cpp SurfaceSlopes.cpp BodyFrame.cpp VoronoiCells.cpp GranularStress.cpp
            CriticalLimits.cpp ContinuumTheory.cpp)
target_link_libraries(rubble_analysis PUBLIC rubble_core PRIVATE Eigen3::Eigen)
target_include_directories(rubble_analysis SYSTEM PRIVATE ${VORO_INCLUDE_DIR})
target_link_libraries(rubble_analysis PRIVATE ${VORO_LIBRARY})
rubble_project_warnings(rubble_analysis)
