// libFuzzer target: the particle-file and checkpoint reader (readSnapshot, readParticleFile; issue
// 15, "Fuzzing"). Structure-aware: the input describes a file — which attributes, groups and
// datasets it has, their shapes, element types and values — and the target writes that file with
// the HDF5 writer and reads it back, so the fuzzer explores what our reader does with every
// combination of missing, misshapen, mistyped and non-finite content (libhdf5's own on-disk format
// parser is not the subject). Any input must give a state or an IoError/InputError naming the
// file; anything else (a crash, std::bad_alloc, an out-of-range read) is a bug. A state that is
// read must be consistent: every field sized for n particles, history tables of matching lengths,
// finite history.
#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/Snapshot.hpp"

#include <Kokkos_Core.hpp>
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <unistd.h>
#include <vector>

namespace
{
using rubble::Hdf5File;

// How often a part of the file is damaged: drawn once per file (1 in 2 … 1 in 1000 parts), so that
// both the refusals and the reads that succeed are explored.
int damage_odds = 2;
// (An exhausted input reads as zeros: intact.)
bool damaged( FuzzedDataProvider& in ) { return in.ConsumeIntegralInRange<int>( 0, damage_odds ) == damage_odds; }

// A value drawn from the input: intact, a positive O(1) number; damaged, special (0, ±1, NaN, ±inf,
// huge) or raw bits.
double fuzzDouble( FuzzedDataProvider& in )
{
    static const double special[] = { 0.0, 1.0, -1.0, 1e-3, 2.0, NAN, INFINITY, -INFINITY, 1e300, -0.0 };
    if ( !damaged( in ) )
        return in.ConsumeFloatingPointInRange<double>( 0.5, 2.0 );
    if ( in.ConsumeBool() )
        return special[in.ConsumeIntegralInRange<int>( 0, 9 )];
    return in.ConsumeFloatingPoint<double>();
}

std::uint64_t fuzzCount( FuzzedDataProvider& in )
{
    if ( !damaged( in ) )
        return in.ConsumeIntegralInRange<std::uint64_t>( 0, 6 );
    switch ( in.ConsumeIntegralInRange<int>( 0, 7 ) )
    {
    case 0:
        return in.ConsumeIntegral<std::uint64_t>(); // anything, up to 2^64 - 1
    case 1:
        return std::uint64_t( 1 ) << in.ConsumeIntegralInRange<int>( 20, 62 );
    default:
        return in.ConsumeIntegralInRange<std::uint64_t>( 0, 6 );
    }
}

// A dataset of rows x cols (cols 0: rank 1) of float64 (the usual), uint64 or int32; when damaged,
// also absent, a string or of a wrong shape.
void fuzzDataset( FuzzedDataProvider& in, Hdf5File& f, const std::string& name, std::uint64_t rows, int cols,
                  int usual_kind = 2 )
{
    const bool bad = damaged( in );
    const int kind = bad ? in.ConsumeIntegralInRange<int>( 0, 9 ) : usual_kind;
    if ( kind == 0 )
        return; // absent
    if ( kind == 1 )
    {
        f.writeString( name, in.ConsumeRandomLengthString( 16 ) );
        return;
    }
    if ( bad && in.ConsumeBool() ) // a wrong shape
    {
        rows = in.ConsumeIntegralInRange<std::uint64_t>( 0, 6 );
        cols = in.ConsumeIntegralInRange<int>( 0, 4 );
    }
    std::vector<std::uint64_t> dims{ rows };
    if ( cols > 0 )
        dims.push_back( std::uint64_t( cols ) );
    const std::uint64_t count = rows * std::uint64_t( cols > 0 ? cols : 1 );
    if ( rows > 64 || count > 256 )
        return; // the shape was for a claimed count no file of this size holds: leave it out
    if ( kind <= 5 )
    {
        std::vector<double> v( count );
        for ( auto& x : v )
            x = fuzzDouble( in );
        f.writeDataset( name, v, dims );
    }
    else if ( kind <= 7 )
    {
        std::vector<std::uint64_t> v( count );
        for ( auto& x : v )
            x = damaged( in ) ? in.ConsumeIntegralInRange<std::uint64_t>( 0, 8 ) : in.ConsumeIntegral<std::uint64_t>();
        f.writeDataset( name, v, dims );
    }
    else
    {
        std::vector<std::int32_t> v( count );
        for ( auto& x : v )
            x = in.ConsumeIntegralInRange<std::int32_t>( -2, 8 );
        f.writeDataset( name, v, dims );
    }
}

void fuzzAttribute( FuzzedDataProvider& in, Hdf5File& f, const std::string& object, const std::string& name,
                    int usual_type /* 0 double, 1 uint64, 2 int64, 3 string */ )
{
    const int pick = damaged( in ) ? in.ConsumeIntegralInRange<int>( 0, 4 ) : 0;
    const int type = pick < 4 ? ( usual_type + pick ) % 4 : 0;
    if ( pick == 4 )
        return; // absent
    if ( type == 0 )
        f.writeAttribute( object, name, fuzzDouble( in ) );
    else if ( type == 1 )
        f.writeAttribute( object, name, fuzzCount( in ) );
    else if ( type == 2 )
        f.writeAttribute( object, name, in.ConsumeBool() ? std::int64_t( 1 ) : in.ConsumeIntegral<std::int64_t>() );
    else
        f.writeAttribute( object, name, in.ConsumeRandomLengthString( 16 ) );
}

void writeFuzzedFile( FuzzedDataProvider& in, const std::string& path )
{
    static const int odds[] = { 2, 8, 64, 1000 };
    damage_odds = odds[in.ConsumeIntegralInRange<int>( 0, 3 )];
    Hdf5File f( path, Hdf5File::Mode::WriteAtomic );
    if ( !damaged( in ) )
        f.writeAttribute( "/", "format", !damaged( in ) ? "rubble" : "other" );
    if ( !damaged( in ) )
        f.writeAttribute( "/", "schema_version",
                          !damaged( in ) ? rubble::kSnapshotSchemaVersion : in.ConsumeIntegral<std::int64_t>() );
    fuzzAttribute( in, f, "/", "code_version", 3 );
    const bool checkpoint = in.ConsumeBool();
    if ( !damaged( in ) )
        f.writeAttribute( "/", "file_kind", checkpoint ? "checkpoint" : "snapshot" );
    f.createGroup( "/header" );
    for ( const char* a : { "time_s", "dt_s" } )
        fuzzAttribute( in, f, "/header", a, 0 );
    fuzzAttribute( in, f, "/header", "step", 1 );
    const std::uint64_t n = fuzzCount( in );
    if ( !damaged( in ) )
        f.writeAttribute( "/header", "n_particles", n );
    if ( !damaged( in ) )
        f.writeString( "/config", in.ConsumeRandomLengthString( 64 ) );
    f.createGroup( "/particles" );
    rubble::HostState fields( 0 );
    fields.forEachField(
        [&]( const char* name, auto& view )
        {
            using V = std::decay_t<decltype( view )>;
            using T = typename V::non_const_value_type;
            const int usual = std::is_same_v<T, double> ? 2 : std::is_same_v<T, std::int32_t> ? 8 : 6;
            fuzzDataset( in, f, std::string( "/particles/" ) + name, n, V::rank == 2 ? 3 : 0, usual );
        } );
    if ( checkpoint )
    {
        f.createGroup( "/checkpoint" );
        fuzzDataset( in, f, "/checkpoint/rng_state", 4, 0, 6 );
        f.createGroup( "/checkpoint/contacts" );
        const std::uint64_t m = fuzzCount( in );
        fuzzDataset( in, f, "/checkpoint/contacts/id_pair", m, 2, 6 );
        for ( const char* t : { "delta_s", "delta_t", "delta_r", "normal_prev" } )
            fuzzDataset( in, f, std::string( "/checkpoint/contacts/" ) + t, m, 3 );
        if ( in.ConsumeBool() ) // (older checkpoints have no twist: it comes from delta_t)
            fuzzDataset( in, f, "/checkpoint/contacts/twist", m, 0 );
        f.createGroup( "/checkpoint/walls" );
        const std::uint64_t w = fuzzCount( in );
        fuzzDataset( in, f, "/checkpoint/walls/wall_index", w, 0, 6 );
        fuzzDataset( in, f, "/checkpoint/walls/particle_id", w, 0, 6 );
        for ( const char* t : { "delta_s", "delta_t", "delta_r", "normal_prev" } )
            fuzzDataset( in, f, std::string( "/checkpoint/walls/" ) + t, w, 3 );
        if ( in.ConsumeBool() )
            fuzzDataset( in, f, "/checkpoint/walls/twist", w, 0 );
        f.createGroup( "/checkpoint/modules" );
        const int modules = in.ConsumeIntegralInRange<int>( 0, 3 );
        for ( int k = 0; k < modules; ++k )
            fuzzDataset( in, f,
                         "/checkpoint/modules/" + std::string( k == 0 ? "spin_controller" : "m" ) + char( '0' + k ),
                         in.ConsumeIntegralInRange<std::uint64_t>( 0, 24 ), 0 );
    }
    f.commit();
}

// What a successful read promises its callers (the restart, the contact-history import).
void checkConsistent( const rubble::SnapshotData& d )
{
    const auto n = d.particles.numOwned();
    bool ok = d.particles.radius.extent( 0 ) >= std::size_t( n );
    if ( d.is_checkpoint )
    {
        const auto& c = d.checkpoint.contacts;
        const auto& w = d.checkpoint.walls;
        ok = ok && c.id_pair.size() == 2 * c.size() && c.delta_s.size() == 3 * c.size() && c.twist.size() == c.size() &&
             c.delta_r.size() == 3 * c.size() && c.normal_prev.size() == 3 * c.size() &&
             w.wall_index.size() == w.size() && w.delta_s.size() == 3 * w.size() &&
             w.normal_prev.size() == 3 * w.size() && w.twist.size() == w.size();
        for ( double x : c.delta_s )
            ok = ok && std::isfinite( x );
        for ( const auto* t : { &c.twist, &w.twist } )
            for ( double x : *t )
                ok = ok && std::isfinite( x );
    }
    if ( !ok )
        std::abort(); // a read that returned an inconsistent state
}
// RUBBLE_FUZZ_STATS=1: how many inputs were read successfully (the fuzzer should reach that path).
long reads = 0, successes = 0;
void printStats() { std::fprintf( stderr, "fuzz_checkpoint: %ld of %ld files read successfully\n", successes, reads ); }
} // namespace

extern "C" int LLVMFuzzerInitialize( int* argc, char*** argv )
{
    Kokkos::InitArguments args;
    args.num_threads = 1;
    Kokkos::initialize( args );
    if ( std::getenv( "RUBBLE_FUZZ_STATS" ) )
        std::atexit( printStats );
    (void)argc, (void)argv;
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput( const std::uint8_t* data, std::size_t size )
{
    FuzzedDataProvider in( data, size );
    const bool restart = in.ConsumeBool(); // read it as a restart (checkpoint required) or as initial.file
    // A scratch file in the working directory (run-fuzz.sh runs in its WORK folder), removed after each input.
    const std::string path = "fuzz-scratch-" + std::to_string( getpid() ) + "-state.h5";
    struct Remove
    {
        const std::string& p;
        ~Remove() { std::remove( p.c_str() ); }
    } remove_after{ path };
    try
    {
        writeFuzzedFile( in, path );
    }
    catch ( const rubble::IoError& )
    {
        return 0; // the description was not writable (e.g. a name twice): not an input of the reader
    }
    ++reads;
    try
    {
        if ( restart )
            checkConsistent( rubble::readSnapshot( path, /*require_checkpoint=*/true ) );
        else
        {
            rubble::SnapshotData d;
            d.particles = rubble::readParticleFile( path );
            checkConsistent( d );
        }
        ++successes;
    }
    catch ( const rubble::InputError& )
    {
    }
    catch ( const rubble::IoError& )
    {
    }
    return 0;
}
