#include "FlyerClearance.hpp"

#include "Backends.hpp"

#include <cmath>
#include <limits>

namespace rubble
{
namespace
{
// Whether the list may lack a pair at squared distance dist2 with cut r_i + r_j + skin: it holds
// every pair with dist2 < cut^2 (NeighbourList.cpp). The margin keeps a pair at the cut among the
// ones bounded, so rounding can only shorten a clearance.
KOKKOS_INLINE_FUNCTION bool listMayLack( double dist2, double cut ) { return dist2 >= cut * cut * ( 1.0 - 1e-12 ); }

constexpr double kInf = std::numeric_limits<double>::infinity();
} // namespace

template <class ExecSpace>
void FlyerClearance<ExecSpace>::choose( const ExecSpace& space, const Vec3View& x0, const Vec3View& x,
                                        const ScalarView& r, Index n, const RigidMotion& motion, double skin )
{
    _count = 0;
    const RigidMotion f = motion; // (captured by value)
    // The threshold: a quarter skin, doubled until at most kMaxFlyers pass (a pile moving as a
    // whole has no few flyers: then none).
    double threshold = 0.25 * skin;
    Index passing = 0;
    for ( int tries = 0; tries < 16; ++tries, threshold *= 2.0 )
    {
        const double t2 = threshold * threshold;
        passing = 0;
        Kokkos::parallel_reduce(
            "rubble::FlyerClearance::count", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const Index i, Index& c ) { c += residual2( f, load3( x, i ), load3( x0, i ) ) >= t2; },
            passing );
        if ( passing <= kMaxFlyers )
            break;
    }
    if ( passing == 0 || passing > kMaxFlyers )
        return;
    if ( _is_flyer.extent( 0 ) != n )
        _is_flyer = Kokkos::View<std::uint8_t*, MemSpace>( "rubble::FlyerClearance::is_flyer", n );
    else
        Kokkos::deep_copy( space, _is_flyer, 0 );
    if ( _flyers.extent( 0 ) == 0 )
    {
        _flyers = Kokkos::View<Index*, MemSpace>( "rubble::FlyerClearance::flyers", kMaxFlyers );
        _clearance = ScalarView( "rubble::FlyerClearance::clearance", kMaxFlyers );
        _residual = ScalarView( "rubble::FlyerClearance::residual", kMaxFlyers );
    }
    // The flyers in index order (a scan: the same list for any thread count).
    const double t2 = threshold * threshold;
    auto is_flyer = _is_flyer;
    auto flyers = _flyers;
    Kokkos::parallel_scan(
        "rubble::FlyerClearance::pick", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i, Index& offset, const bool last ) {
            if ( residual2( f, load3( x, i ), load3( x0, i ) ) >= t2 )
            {
                if ( last )
                {
                    flyers( offset ) = i;
                    is_flyer( i ) = 1;
                }
                ++offset;
            }
        } );
    _count = passing;

    // c_f: the smallest gap at x from flyer f to a non-flyer the list lacks (one team per flyer).
    auto clearance = _clearance;
    using Policy = Kokkos::TeamPolicy<ExecSpace>;
    Kokkos::parallel_for(
        "rubble::FlyerClearance::clearance", Policy( space, int( passing ), Kokkos::AUTO ),
        KOKKOS_LAMBDA( const typename Policy::member_type& team ) {
            const Index a = flyers( team.league_rank() );
            const Vec3 xa = load3( x, a );
            const double ra = r( a );
            double c = Kokkos::reduction_identity<double>::min(); // (no non-flyer the list lacks)
            Kokkos::parallel_reduce(
                Kokkos::TeamThreadRange( team, n ),
                [&]( const Index j, double& m )
                {
                    if ( is_flyer( j ) )
                        return;
                    const double d2 = norm2( load3( x, j ) - xa );
                    if ( listMayLack( d2, ra + r( j ) + skin ) )
                    {
                        const double g = Kokkos::Experimental::sqrt( d2 ) - ra - r( j );
                        m = g < m ? g : m;
                    }
                },
                Kokkos::Min<double>( c ) );
            Kokkos::single( Kokkos::PerTeam( team ), [&]() { clearance( team.league_rank() ) = c; } );
        } );

    // g_ff': the flyers' gaps to each other, on the host (at most kMaxFlyers^2).
    Kokkos::View<double* [4], MemSpace> at(
        Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::FlyerClearance::at" ), passing );
    Kokkos::parallel_for(
        "rubble::FlyerClearance::gather", Kokkos::RangePolicy<ExecSpace>( space, 0, passing ),
        KOKKOS_LAMBDA( const Index k ) {
            const Index a = flyers( k );
            for ( int d = 0; d < 3; ++d )
                at( k, d ) = x( a, d );
            at( k, 3 ) = r( a );
        } );
    auto h = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), at );
    auto hc = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _clearance );
    _clearance_host.assign( hc.data(), hc.data() + passing ); // (read at every test until the next build)
    _pair_gap.assign( std::size_t( passing ) * passing, kInf );
    for ( Index a = 0; a < passing; ++a )
        for ( Index b = 0; b < passing; ++b )
        {
            if ( a == b )
                continue;
            const Vec3 d( h( a, 0 ) - h( b, 0 ), h( a, 1 ) - h( b, 1 ), h( a, 2 ) - h( b, 2 ) );
            const double d2 = norm2( d );
            if ( listMayLack( d2, h( a, 3 ) + h( b, 3 ) + skin ) )
                _pair_gap[std::size_t( a ) * passing + b] = std::sqrt( d2 ) - h( a, 3 ) - h( b, 3 );
        }
}

template <class ExecSpace>
bool FlyerClearance<ExecSpace>::listHolds( const ExecSpace& space, const Vec3View& x0, const Vec3View& x, Index n,
                                           const RigidMotion& motion, double skin )
{
    const TwoLargest others = RigidMotionFit<ExecSpace>::largestResiduals( space, x0, x, n, motion, _is_flyer );
    const RigidMotion f = motion; // (captured by value)
    auto flyers = _flyers;
    auto residual = _residual;
    Kokkos::parallel_for(
        "rubble::FlyerClearance::residuals", Kokkos::RangePolicy<ExecSpace>( space, 0, _count ),
        KOKKOS_LAMBDA( const Index k ) {
            const Index a = flyers( k );
            residual( k ) = Kokkos::Experimental::sqrt( residual2( f, load3( x, a ), load3( x0, a ) ) );
        } );
    auto d = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _residual );
    TwoLargest rest = others; // the non-flyers, and below the flyers not cleared
    for ( Index a = 0; a < _count; ++a )
    {
        bool cleared = d( a ) + others.first < _clearance_host[a];
        for ( Index b = 0; b < _count && cleared; ++b )
            cleared = d( a ) + d( b ) < _pair_gap[std::size_t( a ) * _count + b];
        if ( !cleared )
            rest.add( d( a ) );
    }
    return rest.first + rest.second < skin;
}

RUBBLE_INSTANTIATE_FOR_BACKENDS( FlyerClearance )
} // namespace rubble
