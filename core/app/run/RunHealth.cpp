#include "RunHealth.hpp"

#include "ForceFieldParams.hpp"

#include "kernels/Reductions.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace rubble
{
RunHealth::RunHealth( const Config& c, double r_min, double max_distance_m )
    : _r_min( r_min ), _max_distance( max_distance_m )
{
    const ContactSettings k = ForceFieldParams::fromConfig( c ).contact;
    _warn = k.overlap_warn_fraction;
    _stop = k.overlap_stop_fraction;
    _target = k.overlap_target_fraction;
}

RunHealth::Problem RunHealth::check( const ParticleState<Mem>& s, const ContactStats* contacts, double k_n,
                                     std::uint64_t step, double t, bool scan_state, const Comm* ranks )
{
    using Exec = Kokkos::DefaultExecutionSpace;
    StateHealth h;
    if ( scan_state && !ranks )
        h = checkHealth( Exec(), s, computeMoments( Exec(), s ).centreOfMass() );
    else if ( scan_state )
    {
        const Moments local = computeMoments( Exec(), s );
        const std::vector<double> m =
            ranks->allgather( std::vector<double>{ local.mass, local.mx[0], local.mx[1], local.mx[2] } );
        Moments all;
        for ( std::size_t k = 0; k + 4 <= m.size(); k += 4 )
        {
            all.mass += m[k];
            for ( int d = 0; d < 3; ++d )
                all.mx[d] += m[k + 1 + d];
        }
        h = checkHealth( Exec(), s, all.centreOfMass() );
        const std::vector<double> found =
            ranks->allgather( std::vector<double>{ double( h.non_finite ), h.max_distance } );
        h = StateHealth();
        for ( std::size_t k = 0; k + 2 <= found.size(); k += 2 )
        {
            h.non_finite += static_cast<int>( found[k] );
            h.max_distance = std::max( h.max_distance, found[k + 1] ); // (NaN: non_finite stops the run first)
        }
    }
    const double overlap = contacts ? contacts->max_overlap / _r_min : 0.0;
    if ( overlap > _warn && overlap > 1.25 * _last_warning && overlap <= _stop )
    {
        std::fprintf( stderr,
                      "rubble: WARNING: step %llu, t = %.6g s: largest overlap %.3g%% of the smallest radius "
                      "(above contact.overlap_warn_fraction = %.3g%%): k_N is too soft for this load or dt too "
                      "large\n",
                      static_cast<unsigned long long>( step ), t, 100 * overlap, 100 * _warn );
        _last_warning = overlap;
    }
    Problem p;
    std::ostringstream os;
    if ( h.non_finite )
        os << h.non_finite << " particle(s) have a non-finite position, velocity or force";
    else if ( !( overlap <= _stop ) )
    {
        os << "the largest overlap is " << 100 * overlap << "% of the smallest radius, above "
           << "contact.overlap_stop_fraction = " << 100 * _stop << "% (k_N = " << k_n << " N/m)";
        p.overlap = true;
    }
    else if ( !( h.max_distance <= _max_distance ) )
        os << "a particle is " << h.max_distance
           << " m from the centre of mass, beyond safety.max_distance_m = " << _max_distance << " m";
    p.what = os.str();
    return p;
}

void RunHealth::noteOverlapAboveTarget( double t, double max_overlap_m, double k_n, double spin_start_s )
{
    const double overlap = max_overlap_m / _r_min;
    if ( _noted || t < spin_start_s || !( overlap > 2.0 * _target ) )
        return;
    std::fprintf( stderr,
                  "rubble: note: t = %.6g s: the largest overlap, %.3g%% of the smallest radius, is %.1f times "
                  "contact.overlap_target_fraction = %.3g%% that the automatic k_N = %.4g N/m was set for; for "
                  "the target set contact.k_n_N_m = %.4g (docs/spinup.md, Convergence)\n",
                  t, 100 * overlap, overlap / _target, 100 * _target, k_n, k_n * overlap / _target );
    _noted = true;
}
} // namespace rubble
