#pragma once
// Host-side helpers shared by the tests: fresh scratch folders under the build tree, the shape
// data beside the project, and the message of an expected InputError.
#include "core/Error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace rubble::test
{
// ../shared/data/shapes beside the project (tests that need it skip when it is absent).
inline const std::string kShapeDataDir = std::string( RUBBLE_SOURCE_DIR ) + "/../shared/data/shapes";

// build/test-scratch/<name>, emptied and created.
inline std::string freshDir( const std::string& name )
{
    const std::filesystem::path d = std::filesystem::path( RUBBLE_BINARY_DIR ) / "test-scratch" / name;
    std::filesystem::remove_all( d );
    std::filesystem::create_directories( d );
    return d.string();
}

// Runs f, expects an Error (InputError unless named: errorOf<RunError>(...)), returns its message.
template <class Error = InputError, class F>
std::string errorOf( F&& f )
{
    try
    {
        f();
    }
    catch ( const Error& e )
    {
        return e.what();
    }
    ADD_FAILURE() << "the expected error was not thrown";
    return "";
}
} // namespace rubble::test
