#include "SpinBranches.hpp"

#include "SpinController.hpp"
#include "SpinParams.hpp"

#include "core/Comm.hpp"
#include "core/Hdf5File.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace fs = std::filesystem;

namespace rubble
{
SpinBranches::SpinBranches( const Config& config, std::string dir, bool quiet )
    : _dir( std::move( dir ) ), _quiet( quiet )
{
    const SpinParams sp = SpinParams::fromConfig( config );
    _max_h = sp.branch_period_max_h;
    _min_h = sp.branch_period_min_h;
    _step_h = sp.branch_step_h;
}

void SpinBranches::afterStep( const SpinController& spin, double t_before, double t, std::uint64_t step,
                              const std::function<void( const std::string& )>& write_checkpoint ) const
{
    const double hi = _max_h, lo = _min_h, grid = _step_h;
    if ( hi <= 0 )
        return;
    const double before = spin.targetPeriodHours( t_before ), now = spin.targetPeriodHours( t );
    // Marks m with now <= m < before (the period falls during spin-up).
    const double m = std::ceil( now / grid - 1e-9 ) * grid;
    if ( !( m < before - 1e-12 && m >= lo - 1e-12 && m <= hi + 1e-12 ) )
        return;
    char name[64];
    std::snprintf( name, sizeof name, "branch_T%.4fh.h5", m );
    const std::string path = ( fs::path( _dir ) / name ).string();
    write_checkpoint( path ); // (collective on several ranks: every rank calls it, rank 0 writes)
    if ( !Comm::world().writes() )
        return;
    const std::string index = ( fs::path( _dir ) / "branches.csv" ).string();
    std::string text;
    if ( fs::exists( index ) )
    {
        std::ifstream in( index );
        text.assign( std::istreambuf_iterator<char>( in ), std::istreambuf_iterator<char>() );
    }
    else
        text = "# period_mark_h, time_s, step, period_at_checkpoint_h, file\n";
    char row[256];
    std::snprintf( row, sizeof row, "%.4f, %.17g, %llu, %.10f, %s\n", m, t, static_cast<unsigned long long>( step ),
                   now, name );
    writeTextFileAtomic( index, text + row );
    if ( !_quiet )
        std::fprintf( stderr,
                      "rubble: branch checkpoint %s (T = %.6f h at t = %.9g s; hold runs: --restart it "
                      "with --set spin.hold_from_s=%.17g)\n",
                      path.c_str(), now, t, t );
}

void SpinBranches::dropAfter( double t ) const
{
    const std::string index = ( fs::path( _dir ) / "branches.csv" ).string();
    if ( !fs::exists( index ) )
        return;
    std::ifstream in( index );
    std::string line, kept;
    while ( std::getline( in, line ) )
    {
        double mark = 0, time = 0;
        if ( line.empty() || line[0] == '#' || std::sscanf( line.c_str(), "%lf, %lf", &mark, &time ) != 2 ||
             time <= t + 1e-9 * std::max( 1.0, std::abs( t ) ) )
            kept += line + "\n";
    }
    in.close();
    writeTextFileAtomic( index, kept );
}
} // namespace rubble
