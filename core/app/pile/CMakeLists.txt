# rubble_pile -> run driver, analysis: the rubble-pile builder (`rubble build`).
#   RadiusDistribution, HcpLattice, SpherePacking: the pieces; RandomPacking: the paper's
#   collapse / shake / settle procedure as solver runs; PileBuilder: shape -> packing -> core ->
#   carve -> density -> pile file. BuildKeys: the [build] keys; RubbleConfigSchema: every floor's
#   sections composed into rubble's configuration schema (installed at start).
add_library(rubble_pile RadiusDistribution.cpp SpherePacking.cpp HcpLattice.cpp RandomPacking.cpp PileBuilder.cpp
            BuildKeys.cpp RubbleConfigSchema.cpp)
target_link_libraries(rubble_pile PUBLIC rubble_run rubble_analysis)
rubble_project_warnings(rubble_pile)
