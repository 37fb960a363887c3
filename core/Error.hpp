#pragma once
// Error types: each message says what went wrong, where (file, key, line), the value and what is
// accepted, so that the CLI can print it as is.
#include <stdexcept>
#include <string>

namespace rubble
{
// Bad user input: configuration, command line, input files.
struct InputError : std::runtime_error
{
    using std::runtime_error::runtime_error;
};
// A file could not be read or written (HDF5 and POSIX failures), or has the wrong schema.
struct IoError : std::runtime_error
{
    using std::runtime_error::runtime_error;
};
// The simulation went wrong (NaN, overlap over the limit, particles escaping).
struct RunError : std::runtime_error
{
    using std::runtime_error::runtime_error;
};
} // namespace rubble
