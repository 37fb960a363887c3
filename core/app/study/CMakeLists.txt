# rubble_study -> run driver, builder, analysis: `rubble study` (top floor).
#   StudyFile: the study TOML; StudyPlan: the job graph, from what is on disk; Tc3Search: the T_c3
#   search's rounds and hold verdicts; Tc3Checks: the convergence checks of a found T_c3; StudyRunner: local child processes side by side, resume, Slurm scripts; StudyTable: the tables.
add_library(rubble_study StudyFile.cpp StudyPlan.cpp Tc3Search.cpp Tc3Checks.cpp StudyRunner.cpp StudyTable.cpp)
target_link_libraries(rubble_study PUBLIC rubble_pile rubble_run PRIVATE tomlplusplus::tomlplusplus)
rubble_project_warnings(rubble_study)
if(Kokkos_ENABLE_CUDA)
  # toml++ does not get through nvcc's front end (as for rubble_config).
  set_source_files_properties(StudyFile.cpp PROPERTIES COMPILE_OPTIONS --host-only)
endif()
