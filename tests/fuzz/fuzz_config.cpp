// libFuzzer target: the TOML configuration reader with the schema (issue 15, "Fuzzing").
// Any bytes must give either a Config or an InputError naming what is wrong; any other exception,
// a crash or a sanitizer report is a bug (each becomes a test in tests/test_config.cpp).
#include "core/Config.hpp"
#include "core/Error.hpp"
#include "core/app/pile/RubbleConfigSchema.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerInitialize( int*, char*** )
{
    rubble::installRubbleConfigSchema();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput( const std::uint8_t* data, std::size_t size )
{
    const std::string text( reinterpret_cast<const char*>( data ), size );
    try
    {
        rubble::Config c = rubble::Config::fromString( text, "fuzz input" );
        // Round trip: the resolved text of a valid configuration is itself valid.
        rubble::Config again = rubble::Config::fromString( c.resolvedToml(), "resolved fuzz input" );
        (void)again;
    }
    catch ( const rubble::InputError& )
    {
    }
    return 0;
}
