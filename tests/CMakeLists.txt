# Tests are written once and run on every enabled backend (Cabana's harness is the model):
# rubble_add_test(NAME SOURCES ... LABELS ...) builds NAME_<Backend> for each backend in
# RUBBLE_TEST_BACKENDS with RUBBLE_TEST_EXECSPACE set; SINGLE tests (host code, or the run driver on
# the default execution space) build once.
# Labels: unit, physics, mpi, long (the default suite excludes long).
include(GoogleTest)
find_package(GTest REQUIRED)

add_library(rubble_test_main OBJECT TestMain.cpp)
target_link_libraries(rubble_test_main PUBLIC rubble_pile GTest::gtest) # (rubble_pile: the configuration schema)

function(rubble_add_test name)
  cmake_parse_arguments(T "SINGLE" "" "SOURCES;LABELS;LIBS" ${ARGN})
  if(T_SINGLE)
    set(_backends Single)   # host code or the run driver (default execution space): built once
  else()
    set(_backends ${RUBBLE_TEST_BACKENDS})
  endif()
  foreach(_b ${_backends})
    if(_b STREQUAL "Single")
      set(_exe ${name})
    else()
      set(_exe ${name}_${_b})
    endif()
    add_executable(${_exe} ${T_SOURCES} $<TARGET_OBJECTS:rubble_test_main>)
    # (rubble_pile: TestMain installs the configuration schema composed there)
    target_link_libraries(${_exe} PRIVATE rubble_core rubble_pile GTest::gtest ${T_LIBS})
    target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    if(NOT _b STREQUAL "Single")
      target_compile_definitions(${_exe} PRIVATE RUBBLE_TEST_EXECSPACE=Kokkos::${_b})
    endif()
    target_compile_definitions(${_exe} PRIVATE RUBBLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               RUBBLE_BINARY_DIR="${PROJECT_BINARY_DIR}")
    rubble_project_warnings(${_exe})
    set(_args "")
    if(_b STREQUAL "OpenMP" OR (_b STREQUAL "Single" AND Kokkos_ENABLE_OPENMP))
      set(_args --kokkos-threads=2)
    endif()
    add_test(NAME ${_exe} COMMAND ${_exe} ${_args})
    set_tests_properties(${_exe} PROPERTIES LABELS "${T_LABELS}"
                         ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=2")
    if(_args)
      # Two threads: ctest -j2 must not run another test beside it (oversubscription).
      set_tests_properties(${_exe} PROPERTIES PROCESSORS 2)
    endif()
  endforeach()
endfunction()

rubble_add_test(test_config SINGLE SOURCES test_config.cpp LABELS unit)
rubble_add_test(test_snapshot SOURCES test_snapshot.cpp LABELS unit)
rubble_add_test(test_particle_state SOURCES test_particle_state.cpp LABELS unit)
rubble_add_test(test_gravity SOURCES test_gravity.cpp LABELS physics LIBS rubble_tree rubble_kernels)
rubble_add_test(test_run SINGLE SOURCES test_run.cpp LABELS physics LIBS rubble_run)
rubble_add_test(test_rank_halo SINGLE SOURCES test_rank_halo.cpp LABELS unit LIBS rubble_run)
# The halo exchange on real ranks (own main: it initialises MPI); one rank here, 2 and 3 in the mpi label.
add_executable(test_rank_halo_mpi test_rank_halo_mpi.cpp)
target_link_libraries(test_rank_halo_mpi PRIVATE rubble_run GTest::gtest)
rubble_project_warnings(test_rank_halo_mpi)
add_test(NAME test_rank_halo_mpi COMMAND test_rank_halo_mpi)
set_tests_properties(test_rank_halo_mpi PROPERTIES LABELS unit)

# The command-line tool itself.
add_test(NAME cli_help COMMAND rubble --help)
add_test(NAME cli_version COMMAND rubble version)
add_test(NAME cli_unknown_key COMMAND rubble run -o ${PROJECT_BINARY_DIR}/test-scratch/cli_unknown_key --set run.dt=1)
set_tests_properties(cli_unknown_key PROPERTIES PASS_REGULAR_EXPRESSION "did you mean 'run.dt_s'")
add_test(NAME cli_study_missing COMMAND rubble study x.toml)
set_tests_properties(cli_study_missing PROPERTIES PASS_REGULAR_EXPRESSION "x.toml")
add_test(NAME cli_study_dry_run COMMAND rubble study ${PROJECT_SOURCE_DIR}/configs/studies/table3-small.toml --dry-run)
set_tests_properties(cli_study_dry_run PROPERTIES PASS_REGULAR_EXPRESSION "piles/RCP-[0-9a-f]+ \\(pile\\): ")
add_test(NAME cli_study_bad_case COMMAND rubble study ${PROJECT_SOURCE_DIR}/configs/studies/tiny.toml --case nope)
set_tests_properties(cli_study_bad_case PROPERTIES PASS_REGULAR_EXPRESSION "--case nope: no such case.*its cases: HCP")
# A whole table for another body from the command line: --set applies to every case, --dir moves it.
add_test(NAME cli_study_set_dir COMMAND rubble study ${PROJECT_SOURCE_DIR}/configs/studies/table3-small.toml --dry-run
                                        --set build.bulk_density_kg_m3=1800 --dir ${PROJECT_BINARY_DIR}/test-scratch/study_dir)
set_tests_properties(cli_study_set_dir PROPERTIES PASS_REGULAR_EXPRESSION "RCP-[0-9a-f]+ \\(pile\\): .*test-scratch/study_dir/piles/RCP-")
add_test(NAME cli_study_bad_set COMMAND rubble study ${PROJECT_SOURCE_DIR}/configs/studies/tiny.toml --dry-run --set contact.mu_x=1)
set_tests_properties(cli_study_bad_set PROPERTIES PASS_REGULAR_EXPRESSION "--set \"contact.mu_x=1\": .*contact.mu_s")
# A case's resolved configuration: its [configuration.RCPC] table's k_N target, its own density, --set last.
add_test(NAME cli_study_show_config COMMAND rubble study ${PROJECT_SOURCE_DIR}/configs/studies/table4-density-small.toml
                                            --show-config --case RCPC-2400 --set run.seed=7)
set_tests_properties(cli_study_show_config PROPERTIES PASS_REGULAR_EXPRESSION
                     "# case RCPC-2400 \\(configuration RCPC\\).*seed = 7.*bulk_density_kg_m3 = 2400.*overlap_target_fraction = 0.00125")
set_tests_properties(cli_study_dry_run cli_study_bad_case cli_study_set_dir cli_study_bad_set cli_study_show_config
                     PROPERTIES LABELS unit)
# The builder's and the shape tool's command lines (embedded shape: no data file needed).
add_test(NAME cli_shape COMMAND rubble shape --period-h 2.26)
set_tests_properties(cli_shape PROPERTIES PASS_REGULAR_EXPRESSION "D_eq +780")
add_test(NAME cli_build_hcp COMMAND rubble build ${PROJECT_SOURCE_DIR}/configs/build-hcp-small.toml
                                    --set build.output=${PROJECT_BINARY_DIR}/test-scratch/cli_build/pile.h5)
set_tests_properties(cli_build_hcp PROPERTIES PASS_REGULAR_EXPRESSION "\\| HCP \\| [0-9]+ \\|")
add_test(NAME cli_build_bad_key COMMAND rubble build ${PROJECT_SOURCE_DIR}/configs/build-hcp-small.toml
                                        --set build.radius_m=3)
set_tests_properties(cli_build_bad_key PROPERTIES PASS_REGULAR_EXPRESSION "build.radius_m")
add_test(NAME cli_theory COMMAND rubble theory --phi-min 30 --phi-max 30)
set_tests_properties(cli_theory PROPERTIES PASS_REGULAR_EXPRESSION "30.00 +0.816497") # sqrt(2/3)
set_tests_properties(cli_shape cli_build_hcp cli_build_bad_key cli_theory PROPERTIES LABELS unit)
add_test(NAME docs_config_in_sync
         COMMAND ${CMAKE_COMMAND} -DRUBBLE=$<TARGET_FILE:rubble> -DDOC=${PROJECT_SOURCE_DIR}/docs/config.md
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckConfigDoc.cmake)
set_tests_properties(cli_help cli_version cli_unknown_key cli_study_missing docs_config_in_sync PROPERTIES LABELS unit)

# Bad input is a clear error (issue 15): Kokkos thread counts, a folder as the configuration,
# non-finite values, a study folder that is a file.
add_test(NAME cli_kokkos_threads_zero COMMAND rubble version --kokkos-threads=0)
set_tests_properties(cli_kokkos_threads_zero PROPERTIES PASS_REGULAR_EXPRESSION "--kokkos-threads=0: accepted: a whole number")
add_test(NAME cli_kokkos_threads_text COMMAND rubble version --kokkos-threads=abc)
set_tests_properties(cli_kokkos_threads_text PROPERTIES PASS_REGULAR_EXPRESSION "--kokkos-threads=abc: accepted")
add_test(NAME cli_config_is_directory COMMAND rubble run ${PROJECT_SOURCE_DIR}/configs)
set_tests_properties(cli_config_is_directory PROPERTIES PASS_REGULAR_EXPRESSION "configs' is a directory")
add_test(NAME cli_shape_nan_period COMMAND rubble shape --period-h nan)
set_tests_properties(cli_shape_nan_period PROPERTIES PASS_REGULAR_EXPRESSION "--period-h: accepted: 0 or a number in")
# (Each run of the embedded default its own folder: two in output/demo at once meet its folder lock.)
add_test(NAME cli_too_many_particles COMMAND rubble run -o ${PROJECT_BINARY_DIR}/test-scratch/cli_too_many --set initial.kind=cloud --set spin.enabled=false
                                              --set initial.n_particles=1000000000)
set_tests_properties(cli_too_many_particles PROPERTIES PASS_REGULAR_EXPRESSION "1000000000 particles need about 2600 GB")
add_test(NAME cli_no_progress COMMAND rubble run -o ${PROJECT_BINARY_DIR}/test-scratch/cli_no_progress --set initial.kind=cloud --set spin.enabled=false --set run.dt_s=1e308)
set_tests_properties(cli_no_progress PROPERTIES PASS_REGULAR_EXPRESSION "the run could not make progress")
add_test(NAME cli_step_budget COMMAND rubble run -o ${PROJECT_BINARY_DIR}/test-scratch/cli_step_budget --set initial.kind=cloud --set spin.enabled=false --set run.dt_s=1e-300)
set_tests_properties(cli_step_budget PROPERTIES PASS_REGULAR_EXPRESSION "[0-9.]+e\\+[0-9]+ steps, more than run.step_budget = 1e\\+09")
add_test(NAME cli_step_budget_stiffness COMMAND rubble run -o ${PROJECT_BINARY_DIR}/test-scratch/cli_step_budget_k --set initial.kind=cloud --set spin.enabled=false
                                                --set contact.k_n_N_m=1e300)
set_tests_properties(cli_step_budget_stiffness PROPERTIES PASS_REGULAR_EXPRESSION "steps, more than run.step_budget")
add_test(NAME cli_build_absurd_count COMMAND rubble build ${PROJECT_SOURCE_DIR}/configs/build-hcp-small.toml
                                             --set build.target_particles=0 --set build.radius_min_m=0.01
                                             --set build.radius_max_m=0.01)
set_tests_properties(cli_build_absurd_count PROPERTIES PASS_REGULAR_EXPRESSION
                     "would place about [0-9.]+e\\+1[0-9] spheres .*more than build.max_particles = 1e\\+07: check build.shape_units")
add_test(NAME cli_infinite_value COMMAND rubble run -o ${PROJECT_BINARY_DIR}/test-scratch/cli_infinite --set run.t_end_s=inf)
set_tests_properties(cli_infinite_value PROPERTIES PASS_REGULAR_EXPRESSION "run.t_end_s' = inf is out of range")
add_test(NAME cli_study_dir_is_file COMMAND rubble study ${PROJECT_SOURCE_DIR}/configs/studies/tiny.toml
                                            --dir ${PROJECT_SOURCE_DIR}/README.md/sub)
set_tests_properties(cli_study_dir_is_file PROPERTIES PASS_REGULAR_EXPRESSION "rubble: error: Not a directory: ")
# ... and exits 2 (the documented code for bad input), not an abort.
add_test(NAME cli_bad_input_exit_code COMMAND ${CMAKE_COMMAND} -E env ${CMAKE_COMMAND} -DRUBBLE=$<TARGET_FILE:rubble>
                                              -P ${PROJECT_SOURCE_DIR}/cmake/CheckExitCode.cmake)
set_tests_properties(cli_kokkos_threads_zero cli_kokkos_threads_text cli_config_is_directory cli_infinite_value
                     cli_shape_nan_period cli_too_many_particles cli_no_progress cli_step_budget
                     cli_step_budget_stiffness cli_build_absurd_count
                     cli_study_dir_is_file cli_bad_input_exit_code PROPERTIES LABELS unit)

# The files as a user reads them: h5py and a real XML parser (skipped without python3-h5py).
add_test(NAME files_h5py_xdmf
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_h5py_xdmf.py $<TARGET_FILE:rubble>
                 ${PROJECT_BINARY_DIR}/test-scratch/h5py_xdmf)
set_tests_properties(files_h5py_xdmf PROPERTIES LABELS unit SKIP_RETURN_CODE 77
                     ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=2")

# scripts/plot-ladder.py: its 1/(R/r) fit against a known law, and the files it writes.
add_test(NAME script_plot_ladder
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_ladder.py
                 ${PROJECT_BINARY_DIR}/test-scratch/plot_ladder)
set_tests_properties(script_plot_ladder PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# A full output disk: one clear line naming the temporary file and "No space left on device", exit 2
# (skipped without a tmpfs mount, i.e. not root).
add_test(NAME run_disk_full COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_disk_full.sh $<TARGET_FILE:rubble>
                                    ${PROJECT_BINARY_DIR}/test-scratch/disk_full)
set_tests_properties(run_disk_full PROPERTIES LABELS unit SKIP_RETURN_CODE 77
                     ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=1")

# Reruns into an output folder: a run killed before its first checkpoint is not replaced silently;
# --resume starts it again; stale temporaries and the old .xmf files go.
add_test(NAME run_output_folder COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_output_folder.sh $<TARGET_FILE:rubble>
                                        ${PROJECT_BINARY_DIR}/test-scratch/output_folder)
set_tests_properties(run_output_folder PROPERTIES LABELS unit ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=1")
add_test(NAME cli_empty_output_dir COMMAND rubble run -o "")
set_tests_properties(cli_empty_output_dir PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "--output-dir: an empty name")

# Fuzzed readers (issue 15): the TOML configuration reader with the schema, the OBJ/CSV mesh readers and the
# particle-file/checkpoint reader, a few seconds each here
# (tests/fuzz/run-fuzz.sh config 600 build/fuzz for ten minutes); skipped without clang's libFuzzer.
add_test(NAME fuzz_config COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run-fuzz.sh config 10 ${PROJECT_BINARY_DIR}/fuzz)
add_test(NAME fuzz_mesh COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run-fuzz.sh mesh 10 ${PROJECT_BINARY_DIR}/fuzz)
add_test(NAME fuzz_checkpoint COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run-fuzz.sh checkpoint 10 ${PROJECT_BINARY_DIR}/fuzz)
set_tests_properties(fuzz_config fuzz_mesh PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77 TIMEOUT 600
                     ENVIRONMENT "KOKKOS_PREFIX=${Kokkos_DIR}/../../..;FUZZ_RUNS=20000")
# (each input of the checkpoint target writes and reads an HDF5 file: ~200 per second)
set_tests_properties(fuzz_checkpoint PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77 TIMEOUT 600
                     ENVIRONMENT "KOKKOS_PREFIX=${Kokkos_DIR}/../../..;FUZZ_RUNS=3000;OMP_PROC_BIND=false;RUBBLE_GENERATED_DIR=${PROJECT_BINARY_DIR}/generated")

# A run stopped by SIGINT/SIGTERM and resumed has the uninterrupted run's time series row for row.
add_test(NAME run_signal_resume
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_signal_resume.py $<TARGET_FILE:rubble>
                 ${PROJECT_BINARY_DIR}/test-scratch/signal_resume)
set_tests_properties(run_signal_resume PROPERTIES LABELS unit SKIP_RETURN_CODE 77
                     ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=1")

rubble_add_test(test_contact_laws SOURCES test_contact_laws.cpp test_contact_frame.cpp test_contact_lanes.cpp
                test_force_sum.cpp LABELS physics
                LIBS rubble_contact rubble_kernels)
# The branch-free law in the vector code that the kernels run (contact/CMakeLists.txt).
rubble_native_sources(test_contact_lanes.cpp)
rubble_add_test(test_contact_detection SOURCES test_contact_detection.cpp LABELS unit LIBS rubble_contact rubble_kernels
                rubble_analysis)
rubble_add_test(test_tree_gravity SOURCES test_tree_gravity.cpp LABELS physics LIBS rubble_tree rubble_kernels)
rubble_add_test(test_shape SINGLE SOURCES test_shape.cpp LABELS physics LIBS rubble_analysis)
rubble_add_test(test_builder SINGLE SOURCES test_builder.cpp LABELS physics LIBS rubble_pile)
rubble_add_test(test_spin SINGLE SOURCES test_spin.cpp test_granular_stress.cpp LABELS physics LIBS rubble_pile)
# Issue 13: a settled random pile held far below failure for five rotations does not creep (~5 min).
rubble_add_test(test_spin_hold SINGLE SOURCES test_spin_hold.cpp LABELS long LIBS rubble_pile)
rubble_add_test(test_studies SINGLE SOURCES test_studies.cpp LABELS unit LIBS rubble_study)
rubble_add_test(test_study_plan SINGLE SOURCES test_study_plan.cpp test_study_table.cpp LABELS unit LIBS rubble_study)
rubble_add_test(test_cpu_budget SINGLE SOURCES test_cpu_budget.cpp LABELS unit LIBS rubble_core)
# The tiny end-to-end study: a complete Table-3 row, and the same table after two hard kills (~25 s).
add_test(NAME study_tiny_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_study_resume.sh $<TARGET_FILE:rubble> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test-scratch/study_tiny)
set_tests_properties(study_tiny_resume PROPERTIES LABELS physics PROCESSORS 2 TIMEOUT 600)

# The floor plan (issue 16): every #include of every folder against tests/check-layering.py's table,
# and the check itself finds planted upward and sibling includes.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check-layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering_finds_planted COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check-layering.py --plant)
set_tests_properties(layering layering_finds_planted PROPERTIES LABELS unit)

# Install and packaging (issue 16): the installed binary, configs, shapes and plot scripts run.
add_test(NAME install_tree COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR}
                                   ${PROJECT_BINARY_DIR}/test-scratch/install)
set_tests_properties(install_tree PROPERTIES LABELS unit ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=1")

# Several MPI ranks (docs/parallel.md): real mpirun on 2 and 3 ranks gives one rank's files bit for
# bit (contacts with walls, direct and tree gravity, the spin-up with its analysis, a restart from 2
# ranks onto 3), and the demo spin-up's T_c1 and T_c2 on 2 ranks equal 1 rank's.
if(RUBBLE_WITH_MPI)
  add_test(NAME mpi_ranks_equal_one
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_ranks.py $<TARGET_FILE:rubble>
                   ${MPIEXEC_EXECUTABLE} ${PROJECT_BINARY_DIR}/test-scratch/mpi_ranks)
  add_test(NAME mpi_spinup_limits
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_ranks.py $<TARGET_FILE:rubble>
                   ${MPIEXEC_EXECUTABLE} ${PROJECT_BINARY_DIR}/test-scratch/mpi_limits --limits-only)
  set_tests_properties(mpi_ranks_equal_one mpi_spinup_limits PROPERTIES LABELS mpi SKIP_RETURN_CODE 77
                       PROCESSORS 2 TIMEOUT 1200)
  foreach(_np 2 3)
    add_test(NAME mpi_halo_exchange_${_np}
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --bind-to none -np ${_np} $<TARGET_FILE:test_rank_halo_mpi>)
    set_tests_properties(mpi_halo_exchange_${_np} PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 300
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  endforeach()
endif()
