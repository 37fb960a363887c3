#pragma once
// One subcommand of bin/rubble: its options (registered on the CLI11 parser) and what it does
// when chosen. Each subcommand lives in its own <Name>Command.cpp; main.cpp only wires them and
// turns every exception into one "rubble: ..." line and the documented exit code (README).
#include <CLI/CLI.hpp>

#include <functional>

namespace rubble
{
struct Subcommand
{
    CLI::App* cli = nullptr;     // the subcommand on the parser (chosen when *cli is true)
    bool needs_kokkos = false;   // Kokkos is initialised first (only the subcommands that compute)
    std::function<int()> action; // runs it; returns the exit status
    bool uses_mpi = false;       // MPI is initialised after Kokkos (`rubble run` under mpirun)
};

Subcommand addRunCommand( CLI::App& app );     // RunCommand.cpp
Subcommand addBuildCommand( CLI::App& app );   // BuildCommand.cpp
Subcommand addStudyCommand( CLI::App& app );   // StudyCommand.cpp
Subcommand addShapeCommand( CLI::App& app );   // ShapeCommand.cpp
Subcommand addTheoryCommand( CLI::App& app );  // TheoryCommand.cpp
Subcommand addInfoCommand( CLI::App& app );    // InfoCommand.cpp
Subcommand addConfigCommand( CLI::App& app );  // ConfigCommand.cpp
Subcommand addVersionCommand( CLI::App& app ); // VersionCommand.cpp

// Validators the subcommands share (CliValidators.cpp).
// An empty name is a mistake (an unset shell variable), not "the default" (issue 15, leftovers).
CLI::Validator notEmptyName();
// A finite number in [lo, hi] (or 0 where zero_ok): issue 15 item 10, nan and 1e-300 gave NaN tables.
CLI::Validator finiteIn( double lo, double hi, bool zero_ok );
} // namespace rubble
