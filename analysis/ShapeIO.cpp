#include "ShapeIO.hpp"

#include "core/Error.hpp"
#include "core/Hdf5File.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{
std::ifstream openText( const std::string& path )
{
    std::ifstream in( path );
    if ( !in )
        throw InputError( "cannot open shape model '" + path +
                          "' (check the path; accepted: .obj, or a vertex CSV "
                          "with its facet CSV)" );
    return in;
}

[[noreturn]] void badLine( const std::string& path, std::size_t line, const std::string& text, const std::string& what )
{
    throw InputError( path + ":" + std::to_string( line ) + ": '" + text + "': " + what );
}

void readObj( const std::string& path, TriangleMesh& mesh )
{
    auto in = openText( path );
    std::string line;
    std::size_t ln = 0;
    while ( std::getline( in, line ) )
    {
        ++ln;
        std::istringstream is( line );
        std::string tag;
        if ( !( is >> tag ) || tag[0] == '#' )
            continue;
        if ( tag == "v" )
        {
            Vec3 v;
            if ( !( is >> v.x >> v.y >> v.z ) )
                badLine( path, ln, line, "a vertex needs three numbers ('v x y z')" );
            mesh.vertices.push_back( v );
        }
        else if ( tag == "f" )
        {
            std::vector<int> idx;
            std::string tok;
            while ( is >> tok )
            {
                const std::string head = tok.substr( 0, tok.find( '/' ) );
                int k = 0;
                try
                {
                    std::size_t used = 0;
                    k = std::stoi( head, &used );
                    if ( used != head.size() )
                        throw std::invalid_argument( head );
                }
                catch ( const std::exception& )
                {
                    badLine( path, ln, line, "facet index '" + tok + "' is not an integer" );
                }
                if ( k == 0 )
                    badLine( path, ln, line, "facet index 0; OBJ indices are 1-based (or negative, relative)" );
                idx.push_back( k > 0 ? k - 1 : static_cast<int>( mesh.vertices.size() ) + k );
            }
            if ( idx.size() < 3 )
                badLine( path, ln, line, "a facet needs at least three vertices" );
            for ( std::size_t k = 1; k + 1 < idx.size(); ++k ) // fan a polygon
                mesh.facets.push_back( { idx[0], idx[k], idx[k + 1] } );
        }
    }
}

std::vector<std::vector<double>> readCsvNumbers( const std::string& path )
{
    auto in = openText( path );
    std::vector<std::vector<double>> rows;
    std::string line;
    std::size_t ln = 0;
    while ( std::getline( in, line ) )
    {
        ++ln;
        if ( !line.empty() && line.back() == '\r' )
            line.pop_back();
        if ( line.find_first_not_of( " \t" ) == std::string::npos || line[0] == '#' )
            continue;
        std::vector<double> row;
        std::stringstream ss( line );
        std::string cell;
        while ( std::getline( ss, cell, ',' ) )
        {
            if ( cell.find_first_not_of( " \t" ) == std::string::npos )
                continue; // trailing empty cells ("i,j,k,,")
            try
            {
                std::size_t used = 0;
                row.push_back( std::stod( cell, &used ) );
                if ( cell.find_first_not_of( " \t", used ) != std::string::npos )
                    throw std::invalid_argument( cell );
            }
            catch ( const std::exception& )
            {
                badLine( path, ln, line, "'" + cell + "' is not a number" );
            }
        }
        rows.push_back( std::move( row ) );
        if ( rows.back().empty() )
            rows.pop_back();
        else
            rows.back().push_back( double( ln ) ); // remember the line for messages
    }
    return rows;
}

std::string siblingFacetFile( const std::string& vert_path )
{
    const fs::path p( vert_path );
    const std::string name = p.filename().string();
    if ( name.find( "facet" ) != std::string::npos && name.find( "vert" ) == std::string::npos )
        throw InputError( "shape model '" + vert_path +
                          "' looks like the facet file of a vertex/facet CSV pair; give the vertex file (e.g. "
                          "'<prefix>_vert*.csv'), its facet file is found beside it" );
    const auto at = name.find( "vert" );
    if ( at != std::string::npos )
    {
        const std::string prefix = name.substr( 0, at );
        std::error_code ec;
        for ( const auto& e : fs::directory_iterator( p.parent_path().empty() ? "." : p.parent_path(), ec ) )
        {
            const std::string other = e.path().filename().string();
            if ( other.rfind( prefix + "facet", 0 ) == 0 && e.path().extension() == ".csv" )
                return e.path().string();
        }
    }
    throw InputError( "shape model '" + vert_path +
                      "': a vertex CSV needs its facet CSV; none named '<prefix>facet*.csv' was found beside it "
                      "(name it explicitly: build.shape_facets_file, or --facets)" );
}

void readCsvPair( const std::string& vert_path, const std::string& facet_path, TriangleMesh& mesh )
{
    for ( const auto& row : readCsvNumbers( vert_path ) )
    {
        const std::size_t n = row.size() - 1; // last entry is the line number
        if ( n != 3 && n != 4 )
            throw InputError( vert_path + ":" + std::to_string( long( row.back() ) ) + ": a vertex row has " +
                              std::to_string( n ) + " numbers; accepted: 'x,y,z' or '0,x,y,z'" );
        const std::size_t o = n - 3;
        mesh.vertices.emplace_back( row[o], row[o + 1], row[o + 2] );
    }
    for ( const auto& row : readCsvNumbers( facet_path ) )
    {
        const std::size_t n = row.size() - 1;
        if ( n != 3 )
            throw InputError( facet_path + ":" + std::to_string( long( row.back() ) ) + ": a facet row has " +
                              std::to_string( n ) + " numbers; accepted: 'i,j,k' (1-based vertex indices)" );
        std::array<int, 3> f{};
        for ( int k = 0; k < 3; ++k )
        {
            if ( row[k] != std::floor( row[k] ) || row[k] < 1 || row[k] > 2147483647.0 ) // (fuzz-found)
                throw InputError( facet_path + ":" + std::to_string( long( row.back() ) ) + ": index " +
                                  std::to_string( row[k] ) + " is not a 1-based vertex number" );
            f[k] = static_cast<int>( row[k] ) - 1;
        }
        mesh.facets.push_back( f );
    }
}
} // namespace

ShapeReadResult readShapeModel( const std::string& path, const std::string& units, const std::string& facet_file )
{
    ShapeReadResult r;
    r.mesh.source = path;
    std::string ext = fs::path( path ).extension().string();
    std::transform( ext.begin(), ext.end(), ext.begin(), []( unsigned char c ) { return std::tolower( c ); } );
    if ( ext == ".obj" )
        readObj( path, r.mesh );
    else if ( ext == ".csv" )
    {
        const std::string facets = facet_file.empty() ? siblingFacetFile( path ) : facet_file;
        r.notes.push_back( "facets from '" + facets + "'" );
        readCsvPair( path, facets, r.mesh );
    }
    else
        throw InputError( "shape model '" + path + "': unknown format '" + ext +
                          "'; accepted: .obj (Wavefront) or .csv (vertex file with a facet file beside it)" );

    if ( units != "m" && units != "km" && units != "auto" )
        throw InputError( "shape model units '" + units + "'; accepted: m, km, auto" );
    const Vec3 e = meshExtents( r.mesh );
    const double largest = std::max( { e.x, e.y, e.z } );
    const bool km = units == "km" || ( units == "auto" && largest < 100.0 );
    if ( units == "auto" )
    {
        char buf[200];
        std::snprintf( buf, sizeof buf, "units: %s (auto: largest extent %.4g %s)", km ? "km" : "m", largest,
                       km ? "< 100, read as km" : ">= 100, read as m" );
        r.notes.push_back( buf );
    }
    if ( km )
        for ( auto& v : r.mesh.vertices )
            v *= 1000.0;
    validateMesh( r.mesh, r.notes );
    return r;
}

void writeShapeGroup( Hdf5File& f, const std::string& group, const TriangleMesh& mesh )
{
    std::vector<double> v;
    for ( const auto& x : mesh.vertices )
        v.insert( v.end(), { x.x, x.y, x.z } );
    std::vector<std::int32_t> t;
    for ( const auto& tri : mesh.facets )
        t.insert( t.end(), tri.begin(), tri.end() );
    f.createGroup( group );
    f.writeDataset( group + "/vertices", v, { mesh.vertices.size(), 3 } );
    f.writeDataset( group + "/facets", t, { mesh.facets.size(), 3 } );
}

TriangleMesh readShapeGroup( const std::string& file, const std::string& group )
{
    Hdf5File f( file, Hdf5File::Mode::Read );
    if ( !f.exists( group + "/vertices" ) )
        throw InputError( "'" + file + "' has no " + group +
                          " group (no shape model stored; a pile written by "
                          "rubble build has one)" );
    const auto v = f.readDataset<double>( group + "/vertices" );
    const auto t = f.readDataset<std::int32_t>( group + "/facets" );
    TriangleMesh m;
    m.source = file + ":" + group;
    for ( std::size_t k = 0; k + 2 < v.size(); k += 3 )
        m.vertices.emplace_back( v[k], v[k + 1], v[k + 2] );
    for ( std::size_t k = 0; k + 2 < t.size(); k += 3 )
        m.facets.push_back( { t[k], t[k + 1], t[k + 2] } );
    return m;
}

void writeObj( const std::string& path, const TriangleMesh& mesh, const std::string& comment )
{
    std::ostringstream os;
    os.precision( 10 );
    os << "# " << comment << "\n# units: m; " << mesh.vertices.size() << " vertices, " << mesh.facets.size()
       << " facets, counter-clockwise seen from outside\n";
    for ( const auto& v : mesh.vertices )
        os << "v " << v.x << " " << v.y << " " << v.z << "\n";
    for ( const auto& f : mesh.facets )
        os << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
    writeTextFileAtomic( path, os.str() );
}
} // namespace rubble
