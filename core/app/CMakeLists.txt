# bin/rubble: the command-line entry point (thin: parse, validate, call the library).
add_executable(rubble main.cpp Info.cpp)
target_link_libraries(rubble PRIVATE rubble_run CLI11::CLI11)
rubble_project_warnings(rubble)
