# The application wing: the floors above the library folders, each on the ones below it.
#   run   (rubble_run)   -> core, kernels, tree, contact, analysis: the run driver, spin-up, limits
#   pile  (rubble_pile)  -> run, analysis: the rubble-pile builder (`rubble build`)
#   study (rubble_study) -> pile, run: `rubble study` (job graph, T_c3 search, tables)
#   cli   (bin/rubble)   -> study, pile, run: the command line, one file per subcommand
add_subdirectory(run)
add_subdirectory(pile)
add_subdirectory(study)
add_subdirectory(cli)
