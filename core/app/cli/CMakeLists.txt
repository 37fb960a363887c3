# bin/rubble: the command-line entry point (thin: parse, validate, call the library). One file per
# subcommand (<Name>Command.cpp, registered by Subcommand.hpp); main.cpp wires them.
# configs/demo.toml is embedded as the default job (`rubble run` without a file).
file(READ ${PROJECT_SOURCE_DIR}/configs/demo.toml RUBBLE_DEMO_TOML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/demo.toml)
configure_file(DemoConfig.hpp.in ${PROJECT_BINARY_DIR}/generated/rubble/DemoConfig.hpp @ONLY)
add_executable(rubble main.cpp CliValidators.cpp RunCommand.cpp BuildCommand.cpp StudyCommand.cpp ShapeCommand.cpp
               TheoryCommand.cpp InfoCommand.cpp ConfigCommand.cpp VersionCommand.cpp)
target_link_libraries(rubble PRIVATE rubble_study rubble_pile CLI11::CLI11)
add_dependencies(rubble rubble_version) # RunCommand.cpp and VersionCommand.cpp print it
rubble_project_warnings(rubble)
