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

namespace
{
// Every rank's (pair contacts, wall contacts, largest overlap[, smallest radius]) rows, `stride`
// values each, combined: the counts summed, the overlap's maximum, the radius's minimum.
ContactStats summedStats( const ContactStats& local, const std::vector<double>& rows, std::size_t stride )
{
    ContactStats s = local;
    s.pair_contacts = s.wall_contacts = 0;
    s.max_overlap = 0;
    for ( std::size_t k = 0; k + stride <= rows.size(); k += stride )
    {
        s.pair_contacts += static_cast<std::size_t>( rows[k] );
        s.wall_contacts += static_cast<std::size_t>( rows[k + 1] );
        s.max_overlap = std::max( s.max_overlap, rows[k + 2] );
        if ( stride > 3 && rows[k + 3] > 0 )
            s.r_min = std::min( s.r_min > 0 ? s.r_min : rows[k + 3], rows[k + 3] );
    }
    return s;
}
} // namespace

ForceField::ForceField( const Config& config, const HostState& h, std::string& log )
{
    const ForceFieldParams fp = ForceFieldParams::fromConfig( config );
    const GravityParams& gp = fp.gravity;
    const ContactSettings& cp = fp.contact;
    _self_gravity = gp.method != "none";
    _refresh = gp.refresh_steps;
    _refresh_s = gp.refresh_s;
    if ( Comm::world().parallel() )
        ( cp.rank_decomposition == "domain" ? _domain : _comm ) = &Comm::world();
    _skin = cp.skin_m;
    _rebalance = cp.rank_rebalance_imbalance;
    if ( gp.method == "tree" )
    {
        _tree = std::make_unique<TreeGravity<Exec>>( TreeParams{ gp.theta, gp.leaf_size, gp.group_size } );
        _tree->setComm( _comm ? _comm : _domain ); // (a domain-decomposed run walks the gathered model's tree)
    }
    _g_ext = gp.external_m_s2;
    const Index n = h.numOwned();
    // (Only what the run uses: 32 bytes per particle of gravity, 48 of predicted velocities.)
    const Index n_gravity = _self_gravity ? n : 0;
    _acc = Kokkos::View<double* [3], Mem>( "rubble::gravity_acc", n_gravity );
    _phi = Kokkos::View<double*, Mem>( "rubble::gravity_phi", n_gravity );
    if ( !cp.enabled || n == 0 )
        return;
    _v_pred = Kokkos::View<double* [3], Mem>( "rubble::v_pred", n );
    _w_pred = Kokkos::View<double* [3], Mem>( "rubble::w_pred", n );

    ContactParams params;
    params.material = cp.material;
    params.skin = cp.skin_m;
    params.rebuild_every_steps = cp.rebuild_every_steps;
    params.lanes = cp.lanes;
    params.scatter = cp.force_sum == "scatter";
    if ( params.scatter && Comm::world().parallel() )
        throw InputError( config.sourceName() +
                          ": contact.force_sum = \"scatter\" runs on one MPI rank (this run has " +
                          std::to_string( Comm::world().size() ) +
                          "); use contact.force_sum = \"gather\", the default, on several ranks" );
    if ( params.scatter && !std::is_same<Mem, Kokkos::HostSpace>::value )
        throw InputError( config.sourceName() + ": contact.force_sum = \"scatter\" needs a host backend (OpenMP or "
                                                "Serial); on a GPU use contact.force_sum = \"gather\", the default" );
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
                   "contact.overlap_target_fraction = 0.0025, random monodisperse piles 0.00125 (docs/spinup.md, "
                   "Convergence). ";
    }
    _k_n = params.material.k_n;
    _overlap_target = cp.overlap_target_fraction;
    _calibrate_at_s = cp.calibrate_stiffness_at_s;
    _contacts = std::make_unique<ContactSolver<Exec>>( params );
}

double ForceField::calibrateStiffness( double overlap )
{
    if ( !_contacts || !_k_n_auto || !( _overlap_target > 0 ) || !( overlap > _overlap_target ) )
        return 1.0;
    const double factor = overlap / _overlap_target;
    ContactMaterial m = _contacts->material();
    m.k_n = _k_n = _k_n * factor;
    _contacts->setMaterial( m );
    _contact_dt /= std::sqrt( factor );
    return factor;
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
    const Comm* shared = _comm ? _comm : _domain;
    if ( _tree )
        _tree->compute( Exec(), p, _acc, _phi );
    else if ( !shared )
        directGravity( Exec(), p, _acc, _phi );
    else
    {
        // Rank r sums the targets [r n / P, (r + 1) n / P), then every rank gets every row.
        const Index n = p.numOwned();
        const int ranks = shared->size();
        std::vector<std::vector<Index>> rows( ranks );
        for ( int r = 0; r < ranks; ++r )
            for ( Index i = n * r / ranks; i < n * ( r + 1 ) / ranks; ++i )
                rows[r].push_back( i );
        const auto& own = rows[shared->rank()];
        directGravityOf( Exec(), p, _acc, _phi, own.empty() ? 0 : own.front(), own.empty() ? 0 : own.back() + 1 );
        auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _acc );
        auto f = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _phi );
        shared->exchangeRows(
            rows, 4,
            [&]( Index i, double* row )
            {
                for ( int d = 0; d < 3; ++d )
                    row[d] = a( i, d );
                row[3] = f( i );
            },
            [&]( Index i, const double* row )
            {
                for ( int d = 0; d < 3; ++d )
                    a( i, d ) = row[d];
                f( i ) = row[3];
            } );
        Kokkos::deep_copy( _acc, a );
        Kokkos::deep_copy( _phi, f );
    }
}

void ForceField::shareContacts( const State& p, double t )
{
    Exec space;
    if ( _partitioned && !_contacts->needsRebuild( space, p, t ) )
        return;
    // Cost of a particle: 1 + its contacts at the last evaluation (every rank has every count).
    const Index n = p.numOwned();
    std::vector<double> cost( n, 1.0 );
    if ( _count_all.extent( 0 ) >= n )
    {
        auto c = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _count_all );
        for ( Index i = 0; i < n; ++i )
            cost[i] += c( i );
    }
    if ( _partitioned && _partition.imbalance( cost ) <= _rebalance )
        return; // the list is rebuilt (ContactSolver), the partition kept
    auto hx = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), p.x );
    auto hid = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), p.id );
    std::vector<double> x( 3 * n );
    std::vector<std::uint64_t> ids( n );
    for ( Index i = 0; i < n; ++i )
    {
        for ( int d = 0; d < 3; ++d )
            x[3 * i + d] = hx( i, d );
        ids[i] = hid( i );
    }
    if ( _partitioned )
    {
        // Pairs change hands: every rank's touching history, merged, seeds the rebuild (as a
        // checkpoint's does), so a spring follows its pair to the rank that evaluates it now.
        PairHistoryTable pairs;
        WallHistoryTable walls;
        gatherHistory( *_comm, pairs, walls );
        _contacts->importHistory( pairs, walls );
    }
    _partition = RankPartition( _comm->size(), x, ids, cost );
    _ids_host = ids;
    _mine = Kokkos::View<std::uint8_t*, Mem>( "rubble::ForceField::mine", n );
    auto m = Kokkos::create_mirror_view( _mine );
    for ( Index i = 0; i < n; ++i )
        m( i ) = _partition.owner( i ) == _comm->rank() ? 1 : 0;
    Kokkos::deep_copy( _mine, m );
    _contacts->setOwnedMask( _mine );
    _contacts->invalidate();
    _partitioned = true;
}

void ForceField::exchangeForces( const State& p )
{
    const Index n = p.numOwned();
    auto f = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), p.force );
    auto tq = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), p.torque );
    if ( _count_all.extent( 0 ) < n )
        _count_all = Kokkos::View<int*, Mem>( "rubble::ForceField::count_all", n );
    const auto first_n = Kokkos::make_pair( Index( 0 ), n );
    Kokkos::deep_copy( Kokkos::subview( _count_all, first_n ), Kokkos::subview( _contacts->contactCount(), first_n ) );
    auto c = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _count_all );
    const auto& rows = _partition.particlesByRank();
    // One collective a step: every rank's rows, and its contact counts and largest overlap after them.
    const ContactStats& local = _contacts->stats();
    std::vector<double> tails;
    _comm->exchangeRows(
        rows, 7,
        [&]( Index i, double* row )
        {
            for ( int d = 0; d < 3; ++d )
            {
                row[d] = f( i, d );
                row[3 + d] = tq( i, d );
            }
            row[6] = c( i );
        },
        [&]( Index i, const double* row )
        {
            for ( int d = 0; d < 3; ++d )
            {
                f( i, d ) = row[d];
                tq( i, d ) = row[3 + d];
            }
            c( i ) = static_cast<int>( row[6] );
        },
        { double( local.pair_contacts ), double( local.wall_contacts ), local.max_overlap }, &tails );
    Kokkos::deep_copy( p.force, f );
    Kokkos::deep_copy( p.torque, tq );
    Kokkos::deep_copy( _count_all, c );
    _stats_all = summedStats( local, tails, 3 );
}

namespace
{
// Every rank's springs of a history table (pairs or walls), kSpringValues per contact, in rank order.
template <class Table>
std::vector<double> gatheredSprings( const Comm& comm, const Table& t )
{
    std::vector<double> mine;
    for ( std::size_t k = 0; k < t.size(); ++k )
        appendSpringValues( t, k, mine );
    return comm.allgather( mine );
}

// The union of every rank's rows of a history table, each contact once (a pair across two ranks'
// particles is in both ranks' tables, with the same bits), in the one-rank order.
PairHistoryTable mergePairTables( const Comm& comm, const PairHistoryTable& t )
{
    const auto ids = comm.allgather( t.id_pair );
    const auto values = gatheredSprings( comm, t );
    std::vector<std::size_t> order( ids.size() / 2 );
    for ( std::size_t k = 0; k < order.size(); ++k )
        order[k] = k;
    auto key = [&]( std::size_t k ) { return std::make_pair( ids[2 * k], ids[2 * k + 1] ); };
    std::stable_sort( order.begin(), order.end(), [&]( std::size_t a, std::size_t b ) { return key( a ) < key( b ); } );
    PairHistoryTable out;
    for ( std::size_t q = 0; q < order.size(); ++q )
    {
        const std::size_t k = order[q];
        if ( q > 0 && key( order[q - 1] ) == key( k ) )
            continue;
        out.id_pair.insert( out.id_pair.end(), { ids[2 * k], ids[2 * k + 1] } );
        addSpringValues( out, &values[kSpringValues * k] );
    }
    return out;
}

WallHistoryTable mergeWallTables( const Comm& comm, const WallHistoryTable& t )
{
    const auto walls = comm.allgather( t.wall_index );
    const auto ids = comm.allgather( t.particle_id );
    const auto values = gatheredSprings( comm, t );
    std::vector<std::size_t> order( ids.size() );
    for ( std::size_t k = 0; k < order.size(); ++k )
        order[k] = k;
    // One rank's order: by wall, then particle id (ContactHistoryStore::touchingOrder). A particle's
    // wall contacts are evaluated on its rank only, so there are no duplicates.
    std::sort( order.begin(), order.end(),
               [&]( std::size_t a, std::size_t b )
               { return walls[a] != walls[b] ? walls[a] < walls[b] : ids[a] < ids[b]; } );
    WallHistoryTable out;
    for ( const std::size_t k : order )
    {
        out.wall_index.push_back( walls[k] );
        out.particle_id.push_back( ids[k] );
        addSpringValues( out, &values[kSpringValues * k] );
    }
    return out;
}
} // namespace

void ForceField::gatherHistory( const Comm& comm, PairHistoryTable& pairs, WallHistoryTable& walls ) const
{
    pairs = mergePairTables( comm, _contacts->exportPairHistory() );
    walls = mergeWallTables( comm, _contacts->exportWallHistory() );
}

void ForceField::setDomainShare( const RankDomain& domain, Index n_owned, Index n_local )
{
    _ranks = &domain;
    if ( !_contacts )
        return;
    Kokkos::View<std::uint8_t*, Mem> mine( "rubble::ForceField::mine", n_local );
    Kokkos::deep_copy( Kokkos::subview( mine, Kokkos::make_pair( Index( 0 ), n_owned ) ), std::uint8_t( 1 ) );
    _contacts->setOwnedMask( mine ); // (the list is rebuilt over the new particles at the next evaluation)
    _mine = mine;
    if ( _v_pred.extent( 0 ) < std::size_t( n_local ) )
    {
        _v_pred = Kokkos::View<double* [3], Mem>( "rubble::v_pred", n_local );
        _w_pred = Kokkos::View<double* [3], Mem>( "rubble::w_pred", n_local );
    }
}

void ForceField::exportHistory( PairHistoryTable& pairs, WallHistoryTable& walls ) const
{
    if ( !_contacts )
        return;
    pairs = _contacts->exportPairHistory();
    walls = _contacts->exportWallHistory();
}

void ForceField::importHistory( const PairHistoryTable& pairs, const WallHistoryTable& walls )
{
    if ( _contacts )
        _contacts->importHistory( pairs, walls );
}

// The sums over the ranks of the counts, the largest overlap and the smallest radius (one small
// all-gather a step). A pair across two ranks is counted once: by the rank of its list owner.
void ForceField::combineDomainStats()
{
    const ContactStats& local = _contacts->stats();
    const std::vector<double> all = _domain->allgather( std::vector<double>{
        double( local.pair_contacts ), double( local.wall_contacts ), local.max_overlap, local.r_min } );
    _stats_all = summedStats( local, all, 4 );
}

void ForceField::compute( const State& p, double t, double dt, std::uint64_t step )
{
    Exec space;
    if ( _contacts )
        predictVelocities( space, p, dt, _v_pred, _w_pred ); // reads F_n: before zeroing
    zeroForces( space, p );
    addForces( p, t, dt, step );
}

void ForceField::kickDriftAndCompute( const State& p, double t, double dt, std::uint64_t step, double pending_dt_half )
{
    kickDriftPredict( Exec(), p, dt, static_cast<bool>( _contacts ), _v_pred, _w_pred, pending_dt_half );
    addForces( p, t, dt, step );
}

void ForceField::kick( const State& p, double dt_half ) const { rubble::kick( Exec(), p, dt_half ); }

void ForceField::addForces( const State& p, double t, double dt, std::uint64_t step )
{
    Exec space;
    if ( _self_gravity )
    {
        const ScopedPhase timed( _timers, Phase::Gravity );
        // (A domain-decomposed rank: the field of the whole model, gathered, in the file order.)
        if ( dt == 0.0 || step % static_cast<std::uint64_t>( _refresh ) == 0 )
        {
            if ( _ranks )
            {
                const State& whole = _ranks->gatherSources( p );
                evaluateGravity( whole );
            }
            else
                evaluateGravity( p );
        }
        if ( _ranks )
            addGravityForce( space, p, _acc, _ranks->fileOrder() );
        else
            addGravityForce( space, p, _acc );
    }
    if ( norm2( _g_ext ) > 0 ) // ramped linearly from 0 over gravity.external_ramp_s (quasi-static loading)
        addUniformField( space, p, ( _g_ramp > 0 && t < _g_ramp ? t / _g_ramp : 1.0 ) * _g_ext );
    if ( _contacts )
    {
        if ( _comm )
        {
            const ScopedPhase timed( _timers, Phase::RankExchange );
            shareContacts( p, t );
        }
        _contacts->addForces( space, p, _v_pred, _w_pred, t, dt );
        _evaluated = true;
        if ( _domain )
        {
            const ScopedPhase timed( _timers, Phase::RankExchange );
            combineDomainStats();
        }
        if ( _comm )
        {
            const ScopedPhase timed( _timers, Phase::RankExchange );
            exchangeForces( p );
        }
    }
}

std::string ForceField::setTimeStep( double dt )
{
    if ( !( _refresh_s > 0.0 ) || !_self_gravity || !( dt > 0.0 ) )
        return "";
    const double steps = std::floor( _refresh_s / dt * ( 1.0 + 1e-12 ) );
    _refresh = steps < 1.0 ? 1 : ( steps > 1e6 ? 1000000 : static_cast<int>( steps ) );
    char line[200];
    std::snprintf( line, sizeof line, "self-gravity every %d steps (%.4g s; gravity.refresh_s = %g s)", _refresh,
                   _refresh * dt, _refresh_s );
    return line;
}

double ForceField::potentialEnergy( const State& p ) const
{
    return _self_gravity ? rubble::potentialEnergy( Exec(), p, _phi ) : 0.0;
}

Kokkos::View<int*, ForceField::Mem> ForceField::contactCount() const
{
    if ( !_contacts )
        return Kokkos::View<int*, Mem>();
    if ( _domain && _ranks )
    {
        // Every rank's (file order, count) of its particles, into the whole model's order.
        auto order = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _ranks->fileOrder() );
        auto count = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _contacts->contactCount() );
        auto mine = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _mine );
        std::vector<double> rows;
        const std::size_t n = std::min( { order.extent( 0 ), count.extent( 0 ), mine.extent( 0 ) } );
        for ( std::size_t i = 0; i < n; ++i )
            if ( mine( i ) )
                rows.insert( rows.end(), { double( order( i ) ), double( count( i ) ) } );
        const std::vector<double> all = _domain->allgather( rows );
        _count_all = Kokkos::View<int*, Mem>( "rubble::ForceField::count_all", _ranks->total() );
        auto whole = Kokkos::create_mirror_view( _count_all );
        for ( std::size_t k = 0; k + 2 <= all.size(); k += 2 )
            whole( static_cast<std::size_t>( all[k] ) ) = static_cast<int>( all[k + 1] );
        Kokkos::deep_copy( _count_all, whole );
        return _count_all;
    }
    return _comm ? _count_all : _contacts->contactCount();
}

Kokkos::View<int*, ForceField::Mem> ForceField::localContactCount() const
{
    return _contacts ? _contacts->contactCount() : Kokkos::View<int*, Mem>();
}

void ForceField::saveTo( CheckpointState& c ) const
{
    if ( _contacts )
    {
        c.contact_blocks = PairHistoryBlocks();
        if ( _comm || _domain )
            gatherHistory( _comm ? *_comm : *_domain, c.contacts, c.walls );
        else
        {
            // One rank: the pairs' rows go to the file a block at a time (no whole table in memory).
            c.contacts = PairHistoryTable();
            c.contact_blocks = _contacts->exportPairHistoryBlocks();
            c.walls = _contacts->exportWallHistory();
        }
        c.modules["contact"] = { _k_n };
        const std::vector<double> groups = _contacts->scatterGroups(); // (contact.force_sum = "scatter")
        if ( !groups.empty() )
            c.modules["contact_scatter_groups"] = groups;
    }
    if ( _self_gravity && _refresh > 1 )
    {
        // Kept accelerations are state when gravity is refreshed every k steps.
        auto h = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _acc );
        c.modules["gravity_acceleration"].assign( h.data(), h.data() + 3 * h.extent( 0 ) );
    }
}

void ForceField::restoreFrom( const CheckpointState& c, const State& p, const std::string& path )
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
        const auto groups = c.modules.find( "contact_scatter_groups" );
        if ( groups != c.modules.end() )
            _contacts->setScatterGroups( groups->second, "'" + path + "' /checkpoint/modules/contact_scatter_groups" );
        _evaluated = false;
    }
    if ( _self_gravity )
        evaluateGravity( p ); // potentials for the diagnostics (no gravity: nothing to evaluate, and no room)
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
    if ( _comm )
        return mergePairForces( t );
    if ( _domain )
        return gatherPairForces( t );
    out.reserve( t.i.size() );
    for ( std::size_t k = 0; k < t.i.size(); ++k )
        out.push_back( { t.i[k], t.j[k], Vec3( t.force_i[3 * k], t.force_i[3 * k + 1], t.force_i[3 * k + 2] ) } );
    return out;
}

namespace
{
// Every rank's touching pairs, each from one rank (rows of 7: i, j, id_i, id_j, the force on i), in
// the one-rank order (by the id pair; ContactHistoryStore::touchingOrder).
std::vector<PairForce> gatheredByIdPair( const Comm& comm, const std::vector<double>& rows )
{
    constexpr std::size_t kRow = 7;
    const std::vector<double> all = comm.allgather( rows );
    std::vector<std::size_t> pick( all.size() / kRow );
    for ( std::size_t k = 0; k < pick.size(); ++k )
        pick[k] = k;
    std::sort( pick.begin(), pick.end(),
               [&]( std::size_t a, std::size_t b )
               {
                   const double* x = &all[a * kRow];
                   const double* y = &all[b * kRow];
                   return x[2] != y[2] ? x[2] < y[2] : x[3] < y[3];
               } );
    std::vector<PairForce> out;
    out.reserve( pick.size() );
    for ( const std::size_t k : pick )
    {
        const double* r = &all[k * kRow];
        out.push_back( { Index( r[0] ), Index( r[1] ), Vec3( r[4], r[5], r[6] ) } );
    }
    return out;
}
} // namespace

// A domain-decomposed run: each touching pair from the rank of its list owner (its first particle),
// by file order.
std::vector<PairForce> ForceField::gatherPairForces( const ContactSolver<Exec>::PairForceTable& t ) const
{
    auto order = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _ranks->fileOrder() );
    auto mine = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _mine );
    auto ids = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _contacts->particleIds() );
    std::vector<double> rows;
    for ( std::size_t k = 0; k < t.i.size(); ++k )
        if ( mine( t.i[k] ) )
            rows.insert( rows.end(),
                         { double( order( t.i[k] ) ), double( order( t.j[k] ) ), double( ids( t.i[k] ) ),
                           double( ids( t.j[k] ) ), t.force_i[3 * k], t.force_i[3 * k + 1], t.force_i[3 * k + 2] } );
    return gatheredByIdPair( *_domain, rows );
}

// Several ranks sharing the state: each touching pair from the rank of its first particle.
std::vector<PairForce> ForceField::mergePairForces( const ContactSolver<Exec>::PairForceTable& t ) const
{
    if ( _ids_host.size() < _partition.size() )
        throw std::logic_error( "ForceField::mergePairForces: no particle ids" );
    std::vector<double> rows;
    for ( std::size_t k = 0; k < t.i.size(); ++k )
        if ( _partition.owner( t.i[k] ) == _comm->rank() )
            rows.insert( rows.end(),
                         { double( t.i[k] ), double( t.j[k] ), double( _ids_host[t.i[k]] ), double( _ids_host[t.j[k]] ),
                           t.force_i[3 * k], t.force_i[3 * k + 1], t.force_i[3 * k + 2] } );
    return gatheredByIdPair( *_comm, rows );
}
} // namespace rubble
