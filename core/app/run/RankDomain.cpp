#include "RankDomain.hpp"

#include "RankMigration.hpp"
#include "RankPartition.hpp"

#include "contact/RigidMotionFit.hpp"
#include "kernels/Reductions.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rubble
{
namespace
{
// The row of one particle: every field of ParticleState (visitFields, its one list of fields), each
// 1 or 3 doubles, the position first and the radius after it (RankHalo reads x, y, z, radius), the
// others in the list's order, then the particle's place in the file order.
struct RowLayout
{
    std::vector<int> offset; // per field, in visitFields order
    int width = 0, id = 0, order = 0;
};
const RowLayout& rowLayout()
{
    static const RowLayout layout = []
    {
        RowLayout l;
        HostState probe;
        int next = 4;
        HostState::visitFields(
            [&]( const char* name, const auto& view )
            {
                using V = std::decay_t<decltype( view )>;
                const int values = V::rank == 1 ? 1 : static_cast<int>( V::static_extent( 1 ) );
                const std::string field = name;
                int at = next;
                if ( field == "position" || field == "radius" )
                {
                    at = field == "position" ? 0 : 3;
                    if ( values != ( at == 0 ? 3 : 1 ) )
                        throw std::logic_error( "RankDomain: the position must have 3 values, the radius 1" );
                }
                else
                    next += values;
                if ( field == "id" )
                    l.id = at;
                l.offset.push_back( at );
            },
            probe );
        l.order = next;
        l.width = next + 1;
        return l;
    }();
    return layout;
}
// (Functions, not constants: the layout is read from the state's field list after Kokkos starts.)
std::size_t rowWidth() { return static_cast<std::size_t>( rowLayout().width ); }
int idColumn() { return rowLayout().id; }
int orderColumn() { return rowLayout().order; }

// Host access to every field of a state, ghosts included (on a host backend the state's own Views),
// and a particle's row from it and back.
// The mirrors keep the state's layout (a CUDA state's Views are LayoutLeft, a HostState's
// LayoutRight); a field added to ParticleState and not here fails to compile in visitFields below.
template <class State>
struct HostMirrors
{
    template <class V>
    using OnHost = Kokkos::View<typename V::data_type, typename V::array_layout, Kokkos::HostSpace>;
    OnHost<typename State::Vec3View> x, v, omega, force, torque;
    OnHost<typename State::ScalarView> radius, mass, inertia;
    OnHost<typename State::IdView> id;
    OnHost<typename State::TagView> group;
};
template <class State>
struct HostFields
{
    HostMirrors<State> h;

    explicit HostFields( const State& s )
    {
        HostState::visitFields( [&]( const char*, auto& hv, const auto& sv )
                                { hv = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), sv ); },
                                h, s );
    }
    void pack( Index i, double order, double* row ) const
    {
        std::size_t k = 0;
        HostState::visitFields(
            [&]( const char*, const auto& view )
            {
                double* at = row + rowLayout().offset[k++];
                if constexpr ( std::decay_t<decltype( view )>::rank == 1 )
                    at[0] = static_cast<double>( view( i ) );
                else
                    for ( int d = 0; d < 3; ++d )
                        at[d] = view( i, d );
            },
            h );
        row[orderColumn()] = order;
    }
    void unpack( Index i, const double* row ) const
    {
        std::size_t k = 0;
        HostState::visitFields(
            [&]( const char*, const auto& view )
            {
                const double* at = row + rowLayout().offset[k++];
                using V = std::decay_t<decltype( view )>;
                if constexpr ( V::rank == 1 )
                    view( i ) = static_cast<typename V::non_const_value_type>( at[0] );
                else
                    for ( int d = 0; d < 3; ++d )
                        view( i, d ) = at[d];
            },
            h );
    }
    // Back to the state's memory (a no-op where the mirrors are the state's Views).
    void copyTo( const State& s ) const
    {
        HostState::visitFields( [&]( const char*, const auto& sv, const auto& hv ) { Kokkos::deep_copy( sv, hv ); }, s,
                                h );
    }
};

// The sums of a rigid-motion fit (RigidMotionFit.hpp) relative to a point o: sum (x0 - o),
// sum (x - o), sum (x0 - o)(x - o)^T.
using FitSums = SumArray<15>;

// A spring as one row: the two key columns (pair: id_i, id_j; wall: wall index, particle id), then
// its kSpringValues (core/Snapshot.hpp).
constexpr std::size_t kSpringWidth = 2 + kSpringValues;
template <class Table>
void packSpring( const Table& t, std::size_t k, double a, double b, std::vector<double>& out )
{
    out.insert( out.end(), { a, b } );
    appendSpringValues( t, k, out );
}

} // namespace

RankDomain::RankDomain( const Comm& comm, double skin_m, double rebalance, bool rigid_fit )
    : _comm( comm ), _skin( skin_m ), _rebalance( rebalance ), _rigid_fit( rigid_fit )
{
    if ( !( skin_m > 0 ) )
        throw std::logic_error( "RankDomain: the neighbour skin must be positive" );
}

Index RankDomain::ownedCount( const State& local ) const
{
    const auto n = static_cast<Index>( _order.size() );
    if ( local.size() < n )
        throw std::logic_error( "RankDomain: a state of " + std::to_string( local.size() ) + " particles for " +
                                std::to_string( n ) + " owned ones" );
    return n;
}

int RankDomain::ownerOf( double id ) const
{
    const auto it = _owner_of_id.find( static_cast<ParticleId>( id ) );
    if ( it == _owner_of_id.end() )
        throw std::logic_error( "RankDomain: particle id " + std::to_string( id ) + " is in no rank's share" );
    return it->second;
}

// Every rank's (order, id, x, cost) of its owned rows, in file order: the same partition on every rank.
void RankDomain::cutPartition( const std::vector<double>& owned, const std::vector<double>& cost )
{
    constexpr std::size_t kCut = 6;
    std::vector<double> mine;
    const std::size_t n = owned.size() / rowWidth();
    mine.reserve( kCut * n );
    for ( std::size_t i = 0; i < n; ++i )
    {
        const double* row = &owned[i * rowWidth()];
        mine.insert( mine.end(), { row[orderColumn()], row[idColumn()], row[0], row[1], row[2], cost[i] } );
    }
    const std::vector<double> all = sortedRows( _comm.allgather( mine ), kCut, 0, 1 );
    const std::size_t total = all.size() / kCut;
    std::vector<double> x( 3 * total ), c( total );
    std::vector<std::uint64_t> ids( total );
    for ( std::size_t i = 0; i < total; ++i )
    {
        ids[i] = static_cast<std::uint64_t>( all[i * kCut + 1] );
        for ( int d = 0; d < 3; ++d )
            x[3 * i + d] = all[i * kCut + 2 + d];
        c[i] = all[i * kCut + 5];
    }
    cut( x, ids, c );
}

void RankDomain::cut( const std::vector<double>& x, const std::vector<std::uint64_t>& ids,
                      const std::vector<double>& c )
{
    const std::size_t total = ids.size();
    const RankPartition partition( _comm.size(), x, ids, c );
    _owner_of_id.clear();
    _owner_of_id.reserve( total );
    for ( std::size_t i = 0; i < total; ++i )
        _owner_of_id[ids[i]] = partition.owner( i );
    _n_total = static_cast<Index>( total );
    ++_recuts;
}

RankDomain::State RankDomain::distribute( const HostState& all )
{
    const Index n = all.numOwned();
    const HostFields<HostState> h( all );
    // Every rank holds the whole model: each cuts the same partition from it (equal costs, file
    // order) without a gather, and keeps the rows of its own share.
    std::vector<double> x( 3 * std::size_t( n ) );
    std::vector<std::uint64_t> ids( n );
    for ( Index i = 0; i < n; ++i )
    {
        for ( int d = 0; d < 3; ++d )
            x[3 * i + d] = all.x( i, d );
        ids[i] = static_cast<std::uint64_t>( all.id( i ) );
    }
    cut( x, ids, std::vector<double>( n, 1.0 ) );
    std::vector<double> owned;
    for ( Index i = 0; i < n; ++i )
        if ( ownerOf( double( ids[i] ) ) == _comm.rank() )
        {
            owned.resize( owned.size() + rowWidth() );
            h.pack( i, static_cast<double>( i ), &owned[owned.size() - rowWidth()] );
        }
    const std::vector<double> ghosts = _halo.plan( _comm, owned, rowWidth(), _skin );
    return localState( owned, ghosts );
}

std::vector<double> RankDomain::ownedRows( const State& local ) const
{
    const HostFields<State> h( local );
    const Index n = ownedCount( local );
    std::vector<double> rows( rowWidth() * n );
    for ( Index i = 0; i < n; ++i )
        h.pack( i, _order[i], &rows[i * rowWidth()] );
    return rows;
}

RankDomain::State RankDomain::localState( const std::vector<double>& owned, const std::vector<double>& ghosts )
{
    const Index n_owned = static_cast<Index>( owned.size() / rowWidth() );
    const Index n_ghost = static_cast<Index>( ghosts.size() / rowWidth() );
    State s( n_owned, n_ghost );
    const HostFields<State> h( s );
    _order.resize( n_owned );
    for ( Index i = 0; i < n_owned; ++i )
    {
        h.unpack( i, &owned[i * rowWidth()] );
        _order[i] = owned[i * rowWidth() + orderColumn()];
    }
    for ( Index g = 0; g < n_ghost; ++g )
        h.unpack( n_owned + g, &ghosts[g * rowWidth()] );
    h.copyTo( s );
    _order_view = Kokkos::View<Index*, Mem>( "rubble::RankDomain::file_order", n_owned + n_ghost );
    auto order = Kokkos::create_mirror_view( _order_view );
    for ( Index i = 0; i < n_owned; ++i )
        order( i ) = static_cast<Index>( _order[i] );
    for ( Index g = 0; g < n_ghost; ++g )
        order( n_owned + g ) = static_cast<Index>( ghosts[g * rowWidth() + orderColumn()] );
    Kokkos::deep_copy( _order_view, order );
    _x_plan = Kokkos::View<double* [3], Mem>( "rubble::RankDomain::x_plan", n_owned );
    Kokkos::deep_copy( _x_plan, Kokkos::subview( s.x, Kokkos::make_pair( Index( 0 ), n_owned ), Kokkos::ALL ) );
    _x_next = Kokkos::View<double* [3], Mem>( "rubble::RankDomain::x_next", n_owned );
    // The fit's reference point: the centroid of every rank's particles at the plan (the same on all).
    // (With every rank's ghost count, for the halo's size.)
    std::vector<double> centroid( 5, 0.0 );
    for ( Index i = 0; i < n_owned; ++i )
        for ( int d = 0; d < 3; ++d )
            centroid[d] += owned[i * rowWidth() + d];
    centroid[3] = n_owned;
    centroid[4] = n_ghost;
    const std::vector<double> sums = _comm.allgather( centroid );
    double c[4] = {};
    _ghosts_total = _ghosts_max = 0;
    _owned_per_rank.clear();
    for ( std::size_t k = 0; k + 5 <= sums.size(); k += 5 )
    {
        _owned_per_rank.push_back( static_cast<std::size_t>( sums[k + 3] ) );
        for ( int q = 0; q < 4; ++q )
            c[q] += sums[k + q];
        _ghosts_total += static_cast<std::size_t>( sums[k + 4] );
        _ghosts_max = std::max( _ghosts_max, static_cast<std::size_t>( sums[k + 4] ) );
    }
    _fit_origin = c[3] > 0 ? Vec3( c[0] / c[3], c[1] / c[3], c[2] / c[3] ) : Vec3();
    ++_plans;
    return s;
}

bool RankDomain::replanDue( const State& local, double h ) const
{
    // Where the step's drift takes the particles: the next force evaluation's positions.
    const Index n = ownedCount( local );
    auto x = local.x;
    auto v = local.v;
    auto f = local.force;
    auto m = local.mass;
    auto x0 = _x_plan;
    auto next = _x_next;
    double max_d2 = 0.0;
    Kokkos::parallel_reduce(
        "rubble::RankDomain::displacement", Kokkos::RangePolicy<Exec>( 0, n ),
        KOKKOS_LAMBDA( const Index i, double& d2max ) {
            double d2 = 0.0;
            for ( int d = 0; d < 3; ++d )
            {
                next( i, d ) = x( i, d ) + h * ( v( i, d ) + 0.5 * h * f( i, d ) / m( i ) );
                d2 += ( next( i, d ) - x0( i, d ) ) * ( next( i, d ) - x0( i, d ) );
            }
            if ( d2 > d2max )
                d2max = d2;
        },
        Kokkos::Max<double>( max_d2 ) );
    bool due = !( 2.0 * std::sqrt( max_d2 ) < _skin ); // (a NaN re-plans: the health check then stops the run)
    _comm.anyOf( &due, 1 );
    if ( !due || !_rigid_fit )
        return due;
    // Without walls only pair distances matter: the displacement other than the whole model's
    // best-fit rigid motion since the plan bounds them (contact/RigidMotionFit.hpp), so a spinning
    // pile keeps its halo. The fit's sums over every rank's particles, relative to the plan's centroid.
    const Vec3 o = _fit_origin;
    FitSums local_sums;
    Kokkos::parallel_reduce(
        "rubble::RankDomain::fit_sums", Kokkos::RangePolicy<Exec>( 0, n ),
        KOKKOS_LAMBDA( const Index i, FitSums& acc ) {
            const Vec3 a = load3( x0, i ) - o, b = load3( next, i ) - o;
            for ( int d = 0; d < 3; ++d )
            {
                acc.v[d] += a[d];
                acc.v[3 + d] += b[d];
                for ( int e = 0; e < 3; ++e )
                    acc.v[6 + 3 * d + e] += a[d] * b[e];
            }
        },
        local_sums );
    std::vector<double> mine( local_sums.v, local_sums.v + 15 );
    mine.push_back( double( n ) );
    const std::vector<double> all = _comm.allgather( mine );
    double total[16] = {};
    for ( std::size_t k = 0; k + 16 <= all.size(); k += 16 )
        for ( int q = 0; q < 16; ++q )
            total[q] += all[k + q];
    double mm[3][3];
    for ( int d = 0; d < 3; ++d )
        for ( int e = 0; e < 3; ++e )
            mm[d][e] = total[6 + 3 * d + e];
    const RigidMotion motion = rigidMotionFromSums( total[15], o, total, total + 3, mm );
    if ( !motion.valid )
        return true;
    const double residual = RigidMotionFit<Exec>::maxResidual( Exec(), x0, next, n, motion );
    due = !( 2.0 * residual < _skin );
    _comm.anyOf( &due, 1 );
    return due;
}

std::vector<double> RankDomain::ownedCosts( const State& local, const Kokkos::View<int*, Mem>& counts ) const
{
    const Index n = ownedCount( local );
    std::vector<double> cost( n, 1.0 );
    if ( counts.extent( 0 ) >= std::size_t( n ) )
    {
        auto c = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), counts );
        for ( Index i = 0; i < n; ++i )
            cost[i] += c( i );
    }
    return cost;
}

bool RankDomain::recutDue( const State& local, const Kokkos::View<int*, Mem>& counts ) const
{
    const std::vector<double> cost = ownedCosts( local, counts );
    const std::vector<double> per_rank =
        _comm.allgather( std::vector<double>{ std::accumulate( cost.begin(), cost.end(), 0.0 ) } );
    const double mean = std::accumulate( per_rank.begin(), per_rank.end(), 0.0 ) / double( per_rank.size() );
    const double busiest = *std::max_element( per_rank.begin(), per_rank.end() );
    return mean > 0 && busiest > _rebalance * mean * ( 1.0 + 1e-12 );
}

RankDomain::State RankDomain::replan( const State& local, const Kokkos::View<int*, Mem>& counts, bool recut,
                                      PairHistoryTable& pairs, WallHistoryTable& walls )
{
    std::vector<double> owned = ownedRows( local );
    const Index n = ownedCount( local );
    if ( recut )
    {
        const std::vector<double> cost = ownedCosts( local, counts );
        cutPartition( owned, cost );
        std::vector<int> to( n );
        for ( Index i = 0; i < n; ++i )
            to[i] = ownerOf( owned[i * rowWidth() + idColumn()] );
        owned = migrateParticles( _comm, owned, rowWidth(), orderColumn(), to );
        // A pair's spring to the ranks of both its particles, a wall's to its particle's.
        std::vector<double> pair_rows, wall_rows;
        for ( std::size_t k = 0; k < pairs.size(); ++k )
            packSpring( pairs, k, double( pairs.id_pair[2 * k] ), double( pairs.id_pair[2 * k + 1] ), pair_rows );
        for ( std::size_t k = 0; k < walls.size(); ++k )
            packSpring( walls, k, double( walls.wall_index[k] ), double( walls.particle_id[k] ), wall_rows );
        const auto rank_of = [&]( double id ) { return ownerOf( id ); };
        pair_rows = routeSprings( _comm, pair_rows, int( kSpringWidth ), 2, { 0, 1 }, rank_of );
        wall_rows = routeSprings( _comm, wall_rows, int( kSpringWidth ), 2, { 1 }, rank_of );
        pairs = PairHistoryTable();
        walls = WallHistoryTable();
        for ( std::size_t q = 0; q < pair_rows.size(); q += kSpringWidth )
        {
            pairs.id_pair.insert( pairs.id_pair.end(), { static_cast<ParticleId>( pair_rows[q] ),
                                                         static_cast<ParticleId>( pair_rows[q + 1] ) } );
            addSpringValues( pairs, &pair_rows[q + 2] );
        }
        // (Walls in one rank's order: by wall, then particle id.)
        for ( std::size_t q = 0; q < wall_rows.size(); q += kSpringWidth )
        {
            walls.wall_index.push_back( static_cast<std::uint64_t>( wall_rows[q] ) );
            walls.particle_id.push_back( static_cast<ParticleId>( wall_rows[q + 1] ) );
            addSpringValues( walls, &wall_rows[q + 2] );
        }
    }
    const std::vector<double> ghosts = _halo.plan( _comm, owned, rowWidth(), _skin );
    return localState( owned, ghosts );
}

void RankDomain::refreshGhosts( const State& local ) const
{
    const HostFields<State> h( local );
    const std::vector<double> in =
        _halo.refreshRows( _comm, [&]( Index i, double* row ) { h.pack( i, _order[i], row ); } );
    if ( in.size() != rowWidth() * std::size_t( local.numGhost() ) )
        throw std::logic_error( "RankDomain::refreshGhosts: " + std::to_string( in.size() / rowWidth() ) +
                                " ghost rows for " + std::to_string( local.numGhost() ) + " ghosts" );
    for ( Index g = 0; g < local.numGhost(); ++g )
        h.unpack( local.numOwned() + g, &in[g * rowWidth()] );
    h.copyTo( local );
}

const RankDomain::State& RankDomain::gatherSources( const State& local ) const
{
    // The masses and radii do not change in a run: they are gathered with the first call only, then
    // the positions, (file order, x, y, z) per particle, into buffers kept between refreshes.
    const bool first = _sources.numOwned() != _n_total;
    const std::size_t kSource = first ? 6 : 4;
    auto x = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), local.x );
    auto m = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), local.mass );
    auto r = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), local.radius );
    const Index n = ownedCount( local ); // (the state may count its ghosts as owned: ParticleState::withGhostsAsOwned)
    _source_rows.resize( kSource * n );
    for ( Index i = 0; i < n; ++i )
    {
        double* row = &_source_rows[kSource * i];
        row[0] = _order[i];
        for ( int d = 0; d < 3; ++d )
            row[1 + d] = x( i, d );
        if ( first )
        {
            row[4] = m( i );
            row[5] = r( i );
        }
    }
    if ( first )
    {
        // Only the fields gravity reads (x, mass, radius): the others stay empty.
        _sources = State( _n_total );
        _sources.v = _sources.omega = _sources.force = _sources.torque = State::Vec3View();
        _sources.inertia = State::ScalarView();
        _sources.id = State::IdView();
        _sources.group = State::TagView();
    }
    std::vector<std::size_t> counts( _owned_per_rank.size() );
    for ( std::size_t k = 0; k < counts.size(); ++k )
        counts[k] = kSource * _owned_per_rank[k];
    _comm.allgather( _source_rows, counts, _source_all );
    auto ox = Kokkos::create_mirror_view( _sources.x );
    for ( std::size_t q = 0; q < _source_all.size(); q += kSource )
    {
        const auto k = static_cast<std::size_t>( _source_all[q] );
        if ( k >= std::size_t( _sources.numOwned() ) )
            throw std::logic_error( "RankDomain::gatherSources: file order " + std::to_string( k ) + " of " +
                                    std::to_string( _sources.numOwned() ) + " particles" );
        for ( int d = 0; d < 3; ++d )
            ox( k, d ) = _source_all[q + 1 + d];
    }
    Kokkos::deep_copy( _sources.x, ox );
    if ( first )
    {
        auto om = Kokkos::create_mirror_view( _sources.mass );
        auto orad = Kokkos::create_mirror_view( _sources.radius );
        for ( std::size_t q = 0; q < _source_all.size(); q += kSource )
        {
            om( static_cast<std::size_t>( _source_all[q] ) ) = _source_all[q + 4];
            orad( static_cast<std::size_t>( _source_all[q] ) ) = _source_all[q + 5];
        }
        Kokkos::deep_copy( _sources.mass, om );
        Kokkos::deep_copy( _sources.radius, orad );
    }
    return _sources;
}

HostState RankDomain::gather( const State& local ) const
{
    const std::vector<double> all =
        sortedRows( _comm.allgather( ownedRows( local ) ), static_cast<int>( rowWidth() ), orderColumn(), 1 );
    const Index n = static_cast<Index>( all.size() / rowWidth() );
    HostState out( n );
    const HostFields<HostState> h( out );
    for ( Index i = 0; i < n; ++i )
        h.unpack( i, &all[i * rowWidth()] );
    return out;
}
} // namespace rubble
