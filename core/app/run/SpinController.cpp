#include "SpinController.hpp"
#include "SpinParams.hpp"

#include "analysis/BodyFrame.hpp"
#include "analysis/PrincipalAxes.hpp"
#include "core/Error.hpp"
#include "core/Units.hpp"
#include "kernels/RigidBody.hpp"

#include <cmath>
#include <cstdio>
#include <unordered_set>

namespace rubble
{
SpinController::SpinController( const Config& c, const HostState& h ) : _path( SpinPath::fromConfig( c ) )
{
    const SpinParams sp = SpinParams::fromConfig( c );
    _axis_drop = sp.disruption_axis_drop;
    _packing_drop = sp.disruption_packing_drop;
    const Index n = h.numOwned();
    _member = Kokkos::View<std::uint8_t*, Mem>( "rubble::spin_member", n );
    Kokkos::deep_copy( _member, std::uint8_t( 1 ) );
    _n_members = n;
    // Initial radius of the body: largest distance of a sphere's surface from the centre of mass.
    double m = 0;
    Vec3 mx;
    for ( Index i = 0; i < n; ++i )
    {
        m += h.mass( i );
        mx += h.mass( i ) * Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) );
    }
    const Vec3 com = ( 1.0 / m ) * mx;
    double r0 = 0;
    for ( Index i = 0; i < n; ++i )
        r0 = std::max( r0, norm( Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) ) - com ) + h.radius( i ) );
    _shed_radius = sp.shed_distance_factor * r0;
    _centre = com;
}

void SpinController::setDomain( const Comm& comm, const Kokkos::View<Index*, Mem>& order, Index n_owned )
{
    _ranks = &comm;
    _order = order;
    _mine = Kokkos::View<std::uint8_t*, Mem>( "rubble::spin_member_mine", n_owned );
    auto mine = _mine;
    auto member = _member;
    Index n = 0;
    Kokkos::parallel_reduce(
        "rubble::SpinController::mine", Kokkos::RangePolicy<Exec>( 0, n_owned ),
        KOKKOS_LAMBDA( const Index i, Index& count ) {
            mine( i ) = member( order( i ) );
            count += mine( i );
        },
        n );
    _n_mine = n;
}

// p counting this rank's particles only (its ghosts follow them).
SpinController::State SpinController::ownParticles( const State& p ) const
{
    State own = p;
    own.resize( static_cast<Index>( _mine.extent( 0 ) ), 0 );
    return own;
}

// The rank's members farther than the shed radius leave; every rank learns which (by file order).
Index SpinController::updateDomainMembership( const State& p )
{
    const Index before = _n_mine;
    _n_mine = updateMembership( Exec(), ownParticles( p ), _mine, _centre, _shed_radius );
    std::vector<double> shed;
    if ( _n_mine != before )
    {
        auto mine = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _mine );
        auto order = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _order );
        auto member = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _member );
        for ( std::size_t i = 0; i < mine.extent( 0 ); ++i )
            if ( !mine( i ) && member( order( i ) ) )
                shed.push_back( double( order( i ) ) );
    }
    const std::vector<double> all = _ranks->allgather( shed );
    if ( !all.empty() )
    {
        auto member = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _member );
        for ( const double k : all )
            member( static_cast<std::size_t>( k ) ) = 0;
        Kokkos::deep_copy( _member, member );
    }
    return _n_members - static_cast<Index>( all.size() );
}

BodySums SpinController::sumDomainMembers( const State& p ) const
{
    BodySums sums;
    const BodySums local = sumBody( Exec(), ownParticles( p ), Kokkos::View<const std::uint8_t*, Mem>( _mine ) );
    const std::vector<double> all = _ranks->allgather( std::vector<double>( local.v, local.v + 17 ) );
    for ( std::size_t k = 0; k + 17 <= all.size(); k += 17 )
        for ( int q = 0; q < 17; ++q )
            sums.v[q] += all[k + q];
    return sums;
}

void SpinController::measure( const BodySums& sums )
{
    const BodyFrame f = bodyFrame( sums.v );
    _centre = f.centre;
    // Largest-moment axis, its sign continuous with the previous axis.
    Vec3 e3 = f.axes[2];
    if ( dot( e3, _axis ) < 0 )
        e3 = -e3;
    _axis = e3;
    _omega_measured = f.omega;
    const double w = dot( f.omega, e3 );
    _measured_period_h = w != 0 ? 2.0 * units::pi / ( std::abs( w ) * units::hour_s ) : INFINITY;
}

void SpinController::apply( const State& p, double t, double dt )
{
    if ( _n_members == 0 )
        return;
    // Shed the members past the shed radius, then measure the rest (one pass on one rank).
    BodySums sums;
    if ( _ranks )
    {
        _n_members = updateDomainMembership( p );
        if ( _n_members > 0 )
            sums = sumDomainMembers( p );
    }
    else
        sums = shedAndSumBody( Exec(), p, _member, _centre, _shed_radius, _n_members );
    if ( _n_members == 0 )
        return;
    measure( sums );
    if ( _disrupted )
    {
        _rotation = matmul( rotationMatrix( dt * _omega_measured ), _rotation );
        return;
    }
    const Vec3 target = _path.omega( t ) * _axis;
    if ( _ranks )
    {
        addRigidRotation( Exec(), ownParticles( p ), Kokkos::View<const std::uint8_t*, Mem>( _mine ), _centre,
                          target - _omega_measured );
    }
    else
        addRigidRotation( Exec(), p, Kokkos::View<const std::uint8_t*, Mem>( _member ), _centre,
                          target - _omega_measured );
    _omega_measured = target;
    _measured_period_h = _path.periodHours( t );
    _rotation = matmul( rotationMatrix( dt * target ), _rotation );
}

void SpinController::observe( double t, const HostState& h, double eta_b, bool has_packing )
{
    const auto members = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _member );
    const std::vector<std::uint8_t> main_body( members.data(), members.data() + members.extent( 0 ) );
    const PrincipalAxes body = computePrincipalAxes( h, &main_body );
    observe( t, body.ellipsoidRatioBA(), body.ellipsoidRatioCA(), eta_b, has_packing );
}

void SpinController::observe( double t, double ba, double ca, double eta, bool has_packing )
{
    if ( has_packing && !_have_eta_reference && std::isfinite( eta ) )
    {
        _ref_eta = eta;
        _have_eta_reference = true;
    }
    if ( !_have_reference )
    {
        _ref_ba = ba;
        _ref_ca = ca;
        _have_reference = true;
        return;
    }
    if ( _disrupted )
        return;
    char buf[200] = "";
    if ( ba < _ref_ba - _axis_drop )
        std::snprintf( buf, sizeof buf, "b/a fell from %.4f to %.4f", _ref_ba, ba );
    else if ( ca < _ref_ca - _axis_drop )
        std::snprintf( buf, sizeof buf, "c/a fell from %.4f to %.4f", _ref_ca, ca );
    else if ( _have_eta_reference && std::isfinite( eta ) && eta < _ref_eta - _packing_drop )
        std::snprintf( buf, sizeof buf, "eta_B fell from %.4f to %.4f", _ref_eta, eta );
    if ( buf[0] )
    {
        _disrupted = true;
        _t_disrupted = t;
        _reason = buf;
        std::fprintf( stderr, "rubble: global disruption at t = %.6g s (T = %.4f h): %s; the spin is no longer held\n",
                      t, _path.periodHours( t ), buf );
    }
}

void SpinController::saveTo( CheckpointState& c, const HostState& h ) const
{
    std::vector<double> s = { double( _disrupted ),
                              _t_disrupted,
                              double( _have_reference ) + 2.0 * double( _have_eta_reference ),
                              _ref_ba,
                              _ref_ca,
                              _ref_eta,
                              _shed_radius,
                              _centre.x,
                              _centre.y,
                              _centre.z,
                              _axis.x,
                              _axis.y,
                              _axis.z };
    s.insert( s.end(), _rotation.begin(), _rotation.end() );
    c.modules["spin_controller"] = s;
    // Shed particles by id (ids are exact in a double below 2^53).
    auto member = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _member );
    std::vector<double> shed;
    for ( Index i = 0; i < h.numOwned(); ++i )
        if ( !member( i ) )
            shed.push_back( double( h.id( i ) ) );
    c.modules["spin_shed_ids"] = shed;
}

void SpinController::restoreFrom( const CheckpointState& c, const HostState& h )
{
    const auto it = c.modules.find( "spin_controller" );
    if ( it == c.modules.end() || it->second.size() != 22 )
        throw IoError( "checkpoint has no spin controller state (module 'spin_controller'): it was not written by a "
                       "spin-up run" );
    const auto& s = it->second;
    _disrupted = s[0] != 0;
    _t_disrupted = s[1];
    _have_reference = ( int( s[2] ) & 1 ) != 0;
    _have_eta_reference = ( int( s[2] ) & 2 ) != 0;
    _ref_ba = s[3];
    _ref_ca = s[4];
    _ref_eta = s[5];
    _shed_radius = s[6];
    _centre = Vec3( s[7], s[8], s[9] );
    _axis = Vec3( s[10], s[11], s[12] );
    for ( int k = 0; k < 9; ++k )
        _rotation[k] = s[13 + k];
    std::unordered_set<std::uint64_t> shed;
    if ( auto sh = c.modules.find( "spin_shed_ids" ); sh != c.modules.end() )
        for ( double id : sh->second )
            shed.insert( static_cast<std::uint64_t>( id ) );
    auto member = Kokkos::create_mirror_view( _member );
    _n_members = 0;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        member( i ) = shed.count( h.id( i ) ) ? 0 : 1;
        _n_members += member( i );
    }
    Kokkos::deep_copy( _member, member );
}
} // namespace rubble
