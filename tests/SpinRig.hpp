#pragma once
// Shared by the spin-up tests (test_spin.cpp, test_granular_stress.cpp): a small HCP pile of the
// embedded Didymos-like shape, a spin-up run's configuration on it, a diagnostics column, and the
// body's own spin I^-1 L computed here, independently of the controller.
#include "TestHelpers.hpp"

#include "core/Config.hpp"
#include "core/Hdf5File.hpp"
#include "core/app/pile/PileBuilder.hpp"

#include <string>
#include <vector>

namespace rubble::test
{
inline std::string spinDir( const std::string& name ) { return test::freshDir( "spin_" + name ); }

// A small HCP pile of the embedded Didymos-like shape (~400 spheres), built once.
inline std::string smallPile()
{
    static std::string path;
    if ( path.empty() )
    {
        const std::string dir = spinDir( "pile" );
        Config c;
        c.set( "build.packing=hcp" );
        c.set( "build.target_particles=400" );
        c.set( "build.output=" + dir + "/pile.h5" );
        path = buildPile( c, true ).output;
    }
    return path;
}

inline Config spinRun( const std::string& dir, const std::string& pile )
{
    Config c;
    c.set( "initial.kind=file" );
    c.set( "initial.file=" + pile );
    c.set( "gravity.method=direct" );
    c.set( "contact.stiffness_load=static" );
    c.set( "spin.enabled=true" );
    c.set( "output.dir=" + dir );
    c.set( "output.snapshot_interval_s=0" );
    c.set( "output.checkpoint_interval_s=0" );
    c.set( "output.diagnostics_interval_s=200" );
    c.set( "analysis.interval_s=0" ); // every row
    return c;
}

inline std::vector<double> column( const std::string& dir, const char* name )
{
    return Hdf5File( dir + "/diagnostics.h5", Hdf5File::Mode::Read )
        .readDataset<double>( std::string( "/diagnostics/" ) + name );
}

// Independent of the controller: w = I^-1 L of all particles about their centre of mass.
inline Vec3 bodyOmega( const HostState& h )
{
    double m = 0;
    Vec3 c, p;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        m += h.mass( i );
        c += h.mass( i ) * Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) );
        p += h.mass( i ) * Vec3( h.v( i, 0 ), h.v( i, 1 ), h.v( i, 2 ) );
    }
    c *= 1.0 / m;
    const Vec3 vc = ( 1.0 / m ) * p;
    double I[3][3] = {};
    Vec3 L;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        const Vec3 r = Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) ) - c;
        const Vec3 v = Vec3( h.v( i, 0 ), h.v( i, 1 ), h.v( i, 2 ) ) - vc;
        L += h.mass( i ) * cross( r, v ) + h.inertia( i ) * Vec3( h.omega( i, 0 ), h.omega( i, 1 ), h.omega( i, 2 ) );
        for ( int a = 0; a < 3; ++a )
            for ( int b = 0; b < 3; ++b )
                I[a][b] +=
                    h.mass( i ) * ( ( a == b ? norm2( r ) : 0.0 ) - r[a] * r[b] ) + ( a == b ? h.inertia( i ) : 0.0 );
    }
    // Solve I w = L by Cramer's rule.
    auto det = []( double M[3][3] )
    {
        return M[0][0] * ( M[1][1] * M[2][2] - M[1][2] * M[2][1] ) -
               M[0][1] * ( M[1][0] * M[2][2] - M[1][2] * M[2][0] ) +
               M[0][2] * ( M[1][0] * M[2][1] - M[1][1] * M[2][0] );
    };
    const double d = det( I );
    Vec3 w;
    for ( int k = 0; k < 3; ++k )
    {
        double M[3][3];
        for ( int a = 0; a < 3; ++a )
            for ( int b = 0; b < 3; ++b )
                M[a][b] = b == k ? L[a] : I[a][b];
        w[k] = det( M ) / d;
    }
    return w;
}
} // namespace rubble::test
