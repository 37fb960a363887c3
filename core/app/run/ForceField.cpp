#include "ForceField.hpp"

#include "ForceFieldParams.hpp"
#include "SpinParams.hpp"

#include "core/Error.hpp"
#include "core/Units.hpp"
#include "kernels/Leapfrog.hpp"
#include "tree/DirectGravity.hpp"

#include <algorithm>
#include <cmath>

namespace rubble
{
namespace
{
std::vector<Wall> configuredWalls( const WallsParams& w, const std::string& source )
{
    if ( w.kind != "planes" && !w.planes.empty() )
        throw InputError( source + ": walls.planes is given but walls.kind = \"" + w.kind +
                          "\"; set walls.kind = \"planes\" to use them" );
    if ( w.kind == "floor" )
        return { Wall::plane( Vec3( 0, 0, w.floor_z_m ), Vec3( 0, 0, 1 ) ) };
    if ( w.kind == "shell" )
        return { Wall::shell( Vec3(), w.shell_radius_m, w.shake_amplitude_m, w.shake_frequency_hz ) };
    if ( w.kind == "planes" )
    {
        const FloatRows& rows = w.planes;
        if ( rows.empty() )
            throw InputError( source + ": walls.kind = \"planes\" needs at least one row in walls.planes "
                                       "([x_m, y_m, z_m, n_x, n_y, n_z] per plane)" );
        std::vector<Wall> walls;
        for ( std::size_t i = 0; i < rows.size(); ++i )
        {
            const Vec3 point( rows[i][0], rows[i][1], rows[i][2] ), normal( rows[i][3], rows[i][4], rows[i][5] );
            const double length = norm( normal );
            if ( !( length > 0 ) || !std::isfinite( length ) )
                throw InputError( source + ": walls.planes row " + std::to_string( i + 1 ) + " has normal (" +
                                  formatConfigValue( rows[i][3] ) + ", " + formatConfigValue( rows[i][4] ) + ", " +
                                  formatConfigValue( rows[i][5] ) +
                                  "): a plane needs a normal of non-zero, finite length" );
            walls.push_back( Wall::plane( point, normal ) );
        }
        return walls;
    }
    return {};
}
} // namespace

ForceField::ForceField( const Config& config, const HostState& h, std::string& log )
{
    const ForceFieldParams fp = ForceFieldParams::fromConfig( config );
    const GravityParams& gp = fp.gravity;
    const ContactSettings& cp = fp.contact;
    _self_gravity = gp.method != "none";
    _refresh = gp.refresh_steps;
    if ( gp.method == "tree" )
        _tree = std::make_unique<TreeGravity<Exec>>( TreeParams{ gp.theta, gp.leaf_size, gp.group_size } );
    _g_ext = gp.external_m_s2;
    const Index n = h.numOwned();
    _acc = Kokkos::View<double* [3], Mem>( "rubble::gravity_acc", n );
    _phi = Kokkos::View<double*, Mem>( "rubble::gravity_phi", n );
    _v_pred = Kokkos::View<double* [3], Mem>( "rubble::v_pred", n );
    _w_pred = Kokkos::View<double* [3], Mem>( "rubble::w_pred", n );
    if ( !cp.enabled || n == 0 )
        return;

    ContactParams params;
    params.material = cp.material;
    params.skin = cp.skin_m;
    params.walls = configuredWalls( fp.walls, config.sourceName() );
    // Inputs of the stiffness advisor, from the particles: the settled body is assumed at a
    // packing fraction of 0.6 of the grains' mean density.
    StiffnessInput in;
    double m_min = INFINITY, grain_volume = 0.0;
    in.r_min = INFINITY;
    for ( Index i = 0; i < n; ++i )
    {
        in.r_min = std::min( in.r_min, h.radius( i ) );
        in.r_max = std::max( in.r_max, h.radius( i ) );
        m_min = std::min( m_min, h.mass( i ) );
        in.body_mass += h.mass( i );
        grain_volume += 4.0 / 3.0 * units::pi * std::pow( h.radius( i ), 3 );
    }
    in.mu_min = 0.5 * m_min;
    const double rho_bulk = 0.6 * in.body_mass / grain_volume;
    in.body_radius = std::cbrt( in.body_mass / ( 4.0 / 3.0 * units::pi * rho_bulk ) );
    in.external_g = norm( _g_ext );
    _g_ramp = gp.external_ramp_s;
    in.load_factor = cp.load_factor;
    if ( cp.stiffness_load == "impact" )
    {
        double z_lo = INFINITY, z_hi = -INFINITY;
        for ( Index i = 0; i < n; ++i )
        {
            z_lo = std::min( z_lo, h.x( i, 2 ) );
            z_hi = std::max( z_hi, h.x( i, 2 ) );
        }
        const double v_escape = _self_gravity ? std::sqrt( 2.0 * units::G * in.body_mass / in.body_radius ) : 0.0;
        const double v_fall = std::sqrt( 2.0 * in.external_g * ( z_hi - z_lo + 2.0 * in.r_max ) );
        const double shaker = 2.0 * units::pi * fp.walls.shake_frequency_hz * fp.walls.shake_amplitude_m;
        in.impact_speed = std::max( { v_escape, v_fall, shaker } );
    }
    in.overlap_fraction = cp.overlap_target_fraction;
    in.steps_per_collision = cp.steps_per_collision;
    const StiffnessProposal proposal = proposeStiffness( in );
    _k_n_auto = !( params.material.k_n > 0 );
    if ( !_k_n_auto )
    {
        _contact_dt = contactDuration( params.material.k_n, in.mu_min, params.material.eps_n ) / in.steps_per_collision;
        log += "k_N = " + std::to_string( params.material.k_n ) +
               " N/m (contact.k_n_N_m); the automatic choice would be " + std::to_string( proposal.k_n ) + " N/m. ";
    }
    else
    {
        params.material.k_n = proposal.k_n;
        _contact_dt = proposal.dt;
        log += proposal.reason + " ";
        // T_c2 (|d eta_B| > 0.001) of a spin-up is set by the contacts' elastic unloading, which
        // scales as 1/k_N: it converges only below ~0.25% overlap (docs/spinup.md, Convergence).
        constexpr double kConvergedOverlap = 0.0025;
        if ( SpinParams::fromConfig( config ).enabled && in.overlap_fraction > kConvergedOverlap * ( 1.0 + 1e-9 ) )
            log += "Note: at this overlap target T_c2 measures the contacts' elastic unloading as much as dilation "
                   "(it moves by 0.2-0.6 h when k_N doubles at 1%); the spin-up studies use "
                   "contact.overlap_target_fraction = 0.0025 (docs/spinup.md, Convergence). ";
    }
    _k_n = params.material.k_n;
    _contacts = std::make_unique<ContactSolver<Exec>>( params );
}

double ForceField::suggestedTimeStep( const HostState& h, std::string& reason ) const
{
    double dt = INFINITY;
    if ( _self_gravity && h.numOwned() > 1 )
    {
        double r_min = INFINITY, m_max = 0;
        for ( Index i = 0; i < h.numOwned(); ++i )
        {
            r_min = std::min( r_min, h.radius( i ) );
            m_max = std::max( m_max, h.mass( i ) );
        }
        const double t_pair = std::sqrt( r_min * r_min * r_min / ( units::G * m_max ) );
        dt = t_pair / 50.0;
        reason = "gravity: 1/50 of sqrt(r_min^3/(G m_max)) = " + std::to_string( dt ) + " s";
    }
    if ( _contacts && _contact_dt < dt )
    {
        dt = _contact_dt;
        reason = "contacts: collision time / contact.steps_per_collision = " + std::to_string( dt ) + " s";
    }
    if ( !std::isfinite( dt ) )
        throw InputError( "no force sets a time scale (no self-gravity, no contacts): set run.dt_s" );
    return dt;
}

void ForceField::setTimers( PhaseTimers* timers )
{
    _timers = timers;
    if ( _contacts )
        _contacts->setTimers( timers );
}

void ForceField::evaluateGravity( const State& p )
{
    if ( _tree )
        _tree->compute( Exec(), p, _acc, _phi );
    else
        directGravity( Exec(), p, _acc, _phi );
}

void ForceField::compute( const State& p, double t, double dt, std::uint64_t step )
{
    Exec space;
    if ( _contacts )
        predictVelocities( space, p, dt, _v_pred, _w_pred ); // reads F_n: before zeroing
    zeroForces( space, p );
    if ( _self_gravity )
    {
        const ScopedPhase timed( _timers, Phase::Gravity );
        if ( dt == 0.0 || step % static_cast<std::uint64_t>( _refresh ) == 0 )
            evaluateGravity( p );
        addGravityForce( space, p, _acc );
    }
    if ( norm2( _g_ext ) > 0 ) // ramped linearly from 0 over gravity.external_ramp_s (quasi-static loading)
        addUniformField( space, p, ( _g_ramp > 0 && t < _g_ramp ? t / _g_ramp : 1.0 ) * _g_ext );
    if ( _contacts )
        _contacts->addForces( space, p, _v_pred, _w_pred, t, dt );
}

double ForceField::potentialEnergy( const State& p ) const
{
    return _self_gravity ? rubble::potentialEnergy( Exec(), p, _phi ) : 0.0;
}

Kokkos::View<int*, ForceField::Mem> ForceField::contactCount() const
{
    return _contacts ? _contacts->contactCount() : Kokkos::View<int*, Mem>();
}

void ForceField::saveTo( CheckpointState& c ) const
{
    if ( _contacts )
    {
        c.contacts = _contacts->exportPairHistory();
        c.walls = _contacts->exportWallHistory();
        c.modules["contact"] = { _k_n };
    }
    if ( _self_gravity && _refresh > 1 )
    {
        // Kept accelerations are state when gravity is refreshed every k steps.
        auto h = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _acc );
        c.modules["gravity_acceleration"].assign( h.data(), h.data() + 3 * h.extent( 0 ) );
    }
}

void ForceField::restoreFrom( const CheckpointState& c, const State& p )
{
    if ( _contacts )
    {
        const auto it = c.modules.find( "contact" );
        if ( _k_n_auto && it != c.modules.end() && !it->second.empty() && it->second[0] != _k_n )
        {
            // The run chose k_N at its start: keep it (the automatic choice from today's positions differs).
            ContactMaterial m = _contacts->material();
            m.k_n = _k_n = it->second[0];
            _contacts->setMaterial( m );
        }
        _contacts->importHistory( c.contacts, c.walls );
    }
    evaluateGravity( p ); // potentials for the diagnostics
    const auto acc = c.modules.find( "gravity_acceleration" );
    if ( _self_gravity && _refresh > 1 && acc != c.modules.end() && acc->second.size() == 3 * _acc.extent( 0 ) )
    {
        auto h = Kokkos::create_mirror_view( _acc );
        std::copy( acc->second.begin(), acc->second.end(), h.data() );
        Kokkos::deep_copy( _acc, h );
    }
}
std::vector<PairForce> ForceField::pairForces() const
{
    std::vector<PairForce> out;
    if ( !_contacts )
        return out;
    const auto t = _contacts->exportPairForces();
    out.reserve( t.i.size() );
    for ( std::size_t k = 0; k < t.i.size(); ++k )
        out.push_back( { t.i[k], t.j[k], Vec3( t.force_i[3 * k], t.force_i[3 * k + 1], t.force_i[3 * k + 2] ) } );
    return out;
}
} // namespace rubble
