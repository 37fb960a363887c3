# rubble_run -> core, kernels, tree, contact, analysis: the run driver (top floor).
add_library(rubble_run ForceField.cpp RankPartition.cpp RankHalo.cpp RankMigration.cpp RankDomain.cpp InitialConditions.cpp RunDriver.cpp RunFolder.cpp RunOutputs.cpp JobFolder.cpp RunHealth.cpp RunSchedule.cpp DiagnosticsTable.cpp SpinBranches.cpp SpinParams.cpp SpinPath.cpp SpinController.cpp
            GranularDiagnostics.cpp SpinLimits.cpp
            # the configuration sections this floor reads (RunConfigSections.hpp)
            RunKeys.cpp InitialKeys.cpp ForceFieldKeys.cpp SpinKeys.cpp AnalysisKeys.cpp
            # their typed readers (RunParams.hpp: in the *Keys.cpp files; ForceFieldParams.cpp)
            ForceFieldParams.cpp)
target_link_libraries(rubble_run PUBLIC rubble_core rubble_kernels rubble_tree rubble_contact rubble_analysis)
rubble_project_warnings(rubble_run)
# The leapfrog's host passes in vector lanes (kernels/Leapfrog.hpp, instantiated here by ForceField's
# first half and closing kick).
rubble_native_sources(ForceField.cpp)
