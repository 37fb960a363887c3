// libFuzzer target: the OBJ and vertex/facet CSV shape-model readers, with the mesh validation
// and mass properties behind them (issue 15, "Fuzzing"). The first byte picks the format; for CSV
// the rest is split at the first "\n--\n" into the vertex and the facet file. Any input must give
// a mesh or an InputError/IoError naming the file; anything else is a bug.
#include "analysis/ShapeIO.hpp"
#include "core/Error.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace
{
// Scratch files in the working directory (run-fuzz.sh runs in its WORK folder), removed after each input.
std::string scratch( const char* name ) { return "fuzz-scratch-" + std::to_string( getpid() ) + "-" + name; }

void write( const std::string& path, const std::string& text ) { std::ofstream( path, std::ios::binary ) << text; }
} // namespace

extern "C" int LLVMFuzzerTestOneInput( const std::uint8_t* data, std::size_t size )
{
    if ( size < 1 )
        return 0;
    const bool csv = data[0] & 1;
    const std::string text( reinterpret_cast<const char*>( data ) + 1, size - 1 );
    const std::string v = scratch( "vert.csv" ), f = scratch( "facet.csv" ), p = scratch( "shape.obj" );
    try
    {
        if ( csv )
        {
            const auto cut = text.find( "\n--\n" );
            write( v, text.substr( 0, cut ) );
            write( f, cut == std::string::npos ? std::string() : text.substr( cut + 4 ) );
            rubble::readShapeModel( v, "auto", f );
        }
        else
        {
            write( p, text );
            rubble::readShapeModel( p, "auto" );
        }
    }
    catch ( const rubble::InputError& )
    {
    }
    catch ( const rubble::IoError& )
    {
    }
    for ( const auto& name : { v, f, p } )
        std::remove( name.c_str() );
    return 0;
}
