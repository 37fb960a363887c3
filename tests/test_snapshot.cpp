// Snapshots and checkpoints: bitwise round trip, XDMF that matches the HDF5 datasets, refusal of
// other schema versions, atomic writes, and the appendable diagnostics table.
#include "TestSpace.hpp"

#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/Random.hpp"
#include "core/Snapshot.hpp"
#include "core/TimeSeries.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <unistd.h>

using namespace rubble;

namespace
{
HostState randomState( Index n, std::uint64_t seed )
{
    Random rng( seed );
    HostState p( n );
    for ( Index i = 0; i < n; ++i )
    {
        for ( int d = 0; d < 3; ++d )
        {
            p.x( i, d ) = rng.uniform( -1e3, 1e3 );
            p.v( i, d ) = rng.uniform( -1, 1 ) * 1e-3;
            p.omega( i, d ) = rng.uniform( -1, 1 ) * 1e-4;
            p.force( i, d ) = rng.uniform( -1, 1 ) * 1e6;
            p.torque( i, d ) = rng.uniform( -1, 1 ) * 1e7;
        }
        p.radius( i ) = rng.uniform( 4, 32 );
        p.mass( i ) = rng.uniform( 1e8, 1e9 );
        p.inertia( i ) = 0.4 * p.mass( i ) * p.radius( i ) * p.radius( i );
        p.id( i ) = ( std::uint64_t( 1 ) << 40 ) + 7 * i; // not just 0..n-1
        p.group( i ) = static_cast<int>( i % 3 );
    }
    return p;
}

// Every field, compared bit for bit.
void expectBitwiseEqual( const HostState& a, const HostState& b )
{
    ASSERT_EQ( a.numOwned(), b.numOwned() );
    std::vector<std::pair<const void*, std::size_t>> fa, fb;
    auto collect = [&]( std::vector<std::pair<const void*, std::size_t>>& out )
    {
        return [&]( const char*, auto& view )
        {
            using V = std::decay_t<decltype( view )>;
            out.emplace_back( view.data(), a.numOwned() * ( V::rank == 2 ? 3 : 1 ) * sizeof( typename V::value_type ) );
        };
    };
    a.forEachField( collect( fa ) );
    b.forEachField( collect( fb ) );
    ASSERT_EQ( fa.size(), fb.size() );
    for ( std::size_t k = 0; k < fa.size(); ++k )
        EXPECT_EQ( std::memcmp( fa[k].first, fb[k].first, fa[k].second ), 0 ) << "field " << k << " differs";
}

std::string readText( const std::string& path )
{
    std::ifstream in( path );
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}
} // namespace

TEST( Snapshot, RoundTripIsBitwise )
{
    const auto dir = test::scratchDir( "snapshot_roundtrip" );
    const HostState p = randomState( 257, 1 );
    RunMetadata meta{ 1234.5678901234567, 42, 0.1 + 0.2, "[run]\nt_end_s = 1.0\n" };
    writeSnapshot( dir + "/s.h5", p, meta );
    const SnapshotData back = readSnapshot( dir + "/s.h5" );
    expectBitwiseEqual( p, back.particles );
    EXPECT_EQ( std::memcmp( &back.meta.time_s, &meta.time_s, sizeof( double ) ), 0 );
    EXPECT_EQ( std::memcmp( &back.meta.dt_s, &meta.dt_s, sizeof( double ) ), 0 );
    EXPECT_EQ( back.meta.step, 42u );
    EXPECT_EQ( back.meta.config_toml, meta.config_toml );
    EXPECT_FALSE( back.is_checkpoint );
    // A plain snapshot cannot be used to restart.
    EXPECT_THROW( readSnapshot( dir + "/s.h5", true ), IoError );
}

TEST( Snapshot, CheckpointKeepsHistoryAndModuleState )
{
    const auto dir = test::scratchDir( "checkpoint_roundtrip" );
    const HostState p = randomState( 64, 2 );
    CheckpointState c;
    Random rng( 99 );
    rng.next();
    c.rng_state = rng.state();
    Random continued = rng; // what an uninterrupted run would draw next
    for ( int k = 0; k < 5; ++k )
    {
        c.contacts.id_pair.insert( c.contacts.id_pair.end(), { std::uint64_t( k ), std::uint64_t( k + 10 ) } );
        const Vec3 n( rng.uniform( -1, 1 ), rng.uniform( -1, 1 ), 0.5 );
        for ( int d = 0; d < 3; ++d )
        {
            c.contacts.delta_s.push_back( rng.uniform() * 1e-3 );
            c.contacts.delta_r.push_back( rng.uniform() );
            c.contacts.normal_prev.push_back( n[d] / norm( n ) );
        }
        c.contacts.twist.push_back( rng.uniform() );
    }
    c.walls.wall_index = { 0 };
    c.walls.particle_id = { 3 };
    c.walls.delta_s = { 1, 2, 3 };
    c.walls.delta_r = { 7, 8, 9 };
    c.walls.normal_prev = { 0, 0, 1 };
    c.walls.twist = { -0.25 };
    c.modules["spin_controller"] = { 1.0, 2.5, 1e-300 };
    writeSnapshot( dir + "/c.h5", p, { 10.0, 100, 0.5, "" }, &c );
    const SnapshotData back = readSnapshot( dir + "/c.h5", true );
    EXPECT_TRUE( back.is_checkpoint );
    expectBitwiseEqual( p, back.particles );
    EXPECT_TRUE( back.checkpoint == c );
    Random resumed( 0 );
    resumed.setState( back.checkpoint.rng_state );
    EXPECT_EQ( resumed.next(), continued.next() );

    // The file also holds each twisting spring as a vector, delta_t = twist x normal_prev (M x 3), for
    // readers; a checkpoint written before the twist was stored (delta_t only) restarts from
    // delta_t . normal_prev.
    {
        Hdf5File f( dir + "/c.h5", Hdf5File::Mode::Read );
        const auto delta_t = f.readDataset<double>( "/checkpoint/contacts/delta_t" );
        ASSERT_EQ( delta_t.size(), 15u );
        for ( std::size_t k = 0; k < 15; ++k )
            EXPECT_EQ( delta_t[k], c.contacts.twist[k / 3] * c.contacts.normal_prev[k] );
        EXPECT_EQ( f.readDataset<double>( "/checkpoint/walls/delta_t" ), std::vector<double>( { 0, 0, -0.25 } ) );
    }
    hid_t file = H5Fopen( ( dir + "/c.h5" ).c_str(), H5F_ACC_RDWR, H5P_DEFAULT );
    ASSERT_GE( file, 0 );
    H5Ldelete( file, "/checkpoint/contacts/twist", H5P_DEFAULT );
    H5Ldelete( file, "/checkpoint/walls/twist", H5P_DEFAULT );
    H5Fclose( file );
    const SnapshotData older = readSnapshot( dir + "/c.h5", true );
    ASSERT_EQ( older.checkpoint.contacts.twist.size(), 5u );
    for ( std::size_t k = 0; k < 5; ++k )
        EXPECT_NEAR( older.checkpoint.contacts.twist[k], c.contacts.twist[k], 1e-15 );
    EXPECT_EQ( older.checkpoint.walls.twist, c.walls.twist );
}

// A run on one rank hands the writer its pair history in blocks (PairHistoryBlocks); the file must
// hold exactly what the whole table gives, across several blocks of 65,536 rows and a short last one.
TEST( Snapshot, HistoryWrittenInBlocksEqualsTheWholeTable )
{
    const auto dir = test::scratchDir( "checkpoint_blocks" );
    const HostState p = randomState( 16, 3 );
    CheckpointState whole;
    Random rng( 7 );
    const std::size_t rows = 3 * 65536 + 123;
    for ( std::size_t k = 0; k < rows; ++k )
    {
        whole.contacts.id_pair.insert( whole.contacts.id_pair.end(),
                                       { std::uint64_t( k ), std::uint64_t( 2 * k + 1 ) } );
        const Vec3 n( rng.uniform( -1, 1 ), rng.uniform( -1, 1 ), 0.5 );
        for ( int d = 0; d < 3; ++d )
        {
            whole.contacts.delta_s.push_back( rng.uniform() * 1e-3 );
            whole.contacts.delta_r.push_back( rng.uniform() );
            whole.contacts.normal_prev.push_back( n[d] / norm( n ) );
        }
        whole.contacts.twist.push_back( rng.uniform( -1, 1 ) );
    }
    CheckpointState blocks;
    blocks.contact_blocks.rows = rows;
    int calls = 0;
    blocks.contact_blocks.fill = [&]( std::size_t first, std::size_t count, PairHistoryTable& t )
    {
        ++calls;
        const PairHistoryTable& w = whole.contacts;
        t.id_pair.assign( w.id_pair.begin() + 2 * first, w.id_pair.begin() + 2 * ( first + count ) );
        t.delta_s.assign( w.delta_s.begin() + 3 * first, w.delta_s.begin() + 3 * ( first + count ) );
        t.delta_r.assign( w.delta_r.begin() + 3 * first, w.delta_r.begin() + 3 * ( first + count ) );
        t.normal_prev.assign( w.normal_prev.begin() + 3 * first, w.normal_prev.begin() + 3 * ( first + count ) );
        t.twist.assign( w.twist.begin() + first, w.twist.begin() + first + count );
    };
    writeSnapshot( dir + "/whole.h5", p, { 1.0, 10, 0.5, "" }, &whole );
    writeSnapshot( dir + "/blocks.h5", p, { 1.0, 10, 0.5, "" }, &blocks );
    EXPECT_EQ( calls, 4 );
    const SnapshotData back = readSnapshot( dir + "/blocks.h5", true );
    EXPECT_TRUE( back.checkpoint == whole );
    Hdf5File a( dir + "/whole.h5", Hdf5File::Mode::Read ), b( dir + "/blocks.h5", Hdf5File::Mode::Read );
    for ( const char* name : { "delta_s", "delta_r", "normal_prev", "delta_t", "twist" } )
    {
        const std::string d = std::string( "/checkpoint/contacts/" ) + name;
        EXPECT_EQ( a.datasetDims( d ), b.datasetDims( d ) ) << d;
        EXPECT_EQ( a.readDataset<double>( d ), b.readDataset<double>( d ) ) << d;
    }
    EXPECT_EQ( a.readDataset<std::uint64_t>( "/checkpoint/contacts/id_pair" ),
               b.readDataset<std::uint64_t>( "/checkpoint/contacts/id_pair" ) );

    // A block that does not hold the rows asked for is refused, and nothing is left under the name.
    blocks.contact_blocks.fill = [&]( std::size_t, std::size_t, PairHistoryTable& t ) { t.id_pair = { 1, 2 }; };
    EXPECT_THROW( writeSnapshot( dir + "/bad.h5", p, { 1.0, 10, 0.5, "" }, &blocks ), IoError );
    EXPECT_FALSE( std::filesystem::exists( dir + "/bad.h5" ) );
}

namespace
{
// Every DataItem of the sidecar must name an existing dataset of exactly the stated dimensions and
// type; returns the number of items.
int checkXdmfItems( const std::string& dir, const std::string& stem )
{
    const std::string xml = readText( dir + "/" + stem + ".xmf" );
    EXPECT_NE( xml.find( "<Xdmf Version=\"3.0\">" ), std::string::npos );
    Hdf5File f( dir + "/" + stem + ".h5", Hdf5File::Mode::Read );
    std::regex item( "<DataItem Dimensions=\"([0-9 ]+)\" NumberType=\"(\\w+)\" Precision=\"(\\d)\" "
                     "Format=\"HDF\">([^:<]+):([^<]+)</DataItem>" );
    int items = 0;
    for ( auto it = std::sregex_iterator( xml.begin(), xml.end(), item ); it != std::sregex_iterator(); ++it, ++items )
    {
        const auto& m = *it;
        EXPECT_EQ( m[4].str(), stem + ".h5" );
        const std::string name = m[5].str();
        if ( !f.exists( name ) )
        {
            ADD_FAILURE() << name;
            continue;
        }
        std::ostringstream dims;
        const auto d = f.datasetDims( name );
        for ( std::size_t k = 0; k < d.size(); ++k )
            dims << ( k ? " " : "" ) << d[k];
        EXPECT_EQ( dims.str(), m[1].str() ) << name;
        const std::string type = f.datasetType( name );
        const std::string expect = m[2].str() == "Float" ? "float" : ( m[2].str() == "UInt" ? "uint" : "int" );
        EXPECT_EQ( type, expect + std::to_string( 8 * std::stoi( m[3].str() ) ) ) << name;
    }
    return items;
}
} // namespace

TEST( Snapshot, XdmfMatchesHdf5Datasets )
{
    const auto dir = test::scratchDir( "xdmf" );
    const HostState p = randomState( 33, 3 );
    writeSnapshot( dir + "/snap_1.h5", p, { 5.0, 1, 1.0, "" } );
    EXPECT_NE( readText( dir + "/snap_1.xmf" ).find( "TopologyType=\"Polyvertex\" NumberOfElements=\"33\"" ),
               std::string::npos );
    EXPECT_EQ( checkXdmfItems( dir, "snap_1" ), 10 ); // position + 9 attributes: every field of ParticleState
    // A snapshot with the analysis fields lists them too (scalars, the int RVE index, the tensor).
    writeSnapshot( dir + "/snap_2.h5", p, { 6.0, 2, 1.0, "" }, nullptr,
                   [&]( Hdf5File& f )
                   {
                       f.createGroup( "/analysis" );
                       for ( const auto& a : kAnalysisFields )
                       {
                           const std::string name = std::string( "/analysis/" ) + a.name;
                           if ( a.is_integer )
                               f.writeDataset( name, std::vector<std::int32_t>( 33, -1 ), { 33 } );
                           else if ( a.components == 9 )
                               f.writeDataset( name, std::vector<double>( 33 * 9, 0.0 ), { 33, 9 } );
                           else
                               f.writeDataset( name, std::vector<double>( 33, 0.5 ), { 33 } );
                       }
                   } );
    EXPECT_EQ( checkXdmfItems( dir, "snap_2" ), 10 + int( kAnalysisFields.size() ) );
    EXPECT_NE( readText( dir + "/snap_2.xmf" ).find( "AttributeType=\"Tensor\"" ), std::string::npos );
    // The entry of a file already written (a resumed run's collection) says so as well.
    EXPECT_TRUE( xdmfEntryFor( dir + "/snap_2.h5" ).analysis );
    EXPECT_FALSE( xdmfEntryFor( dir + "/snap_1.h5" ).analysis );
    EXPECT_DOUBLE_EQ( xdmfEntryFor( dir + "/snap_2.h5" ).time_s, 6.0 );
    // The temporal collection lists each snapshot with its time.
    const std::string coll = xdmfCollection( { { "a.h5", 1.0, 3 }, { "b.h5", 2.0, 3 } } );
    EXPECT_NE( coll.find( "CollectionType=\"Temporal\"" ), std::string::npos );
    EXPECT_NE( coll.find( "<Time Value=\"2\"/>" ), std::string::npos );
}

TEST( Snapshot, OtherSchemaVersionIsRefusedClearly )
{
    const auto dir = test::scratchDir( "schema" );
    writeSnapshot( dir + "/old.h5", randomState( 4, 4 ), { 0, 0, 1, "" }, nullptr );
    {
        hid_t file = H5Fopen( ( dir + "/old.h5" ).c_str(), H5F_ACC_RDWR, H5P_DEFAULT );
        ASSERT_GE( file, 0 );
        hid_t attr = H5Aopen( file, "schema_version", H5P_DEFAULT );
        const std::int64_t v = 99;
        ASSERT_GE( H5Awrite( attr, H5T_NATIVE_INT64, &v ), 0 );
        H5Aclose( attr );
        H5Fclose( file );
    }
    try
    {
        readSnapshot( dir + "/old.h5" );
        FAIL() << "schema 99 was accepted";
    }
    catch ( const IoError& e )
    {
        const std::string msg = e.what();
        EXPECT_NE( msg.find( "schema version 99" ), std::string::npos ) << msg;
        EXPECT_NE( msg.find( "reads schema version 1" ), std::string::npos ) << msg;
    }
    std::ofstream( dir + "/not.h5" ) << "plain text";
    EXPECT_THROW( readSnapshot( dir + "/not.h5" ), IoError );
    EXPECT_THROW( readSnapshot( dir + "/missing.h5" ), IoError );
}

// A damaged file is refused with its name and the dataset, never std::bad_alloc or a read past a
// buffer (issue 15, found by tests/fuzz/fuzz_checkpoint.cpp's kind of input): a particle count
// far beyond the datasets, a dataset declaring more elements than memory holds, history tables of
// the wrong shape or with non-finite values.
TEST( Snapshot, DamagedCheckpointsAreRefusedByName )
{
    const auto dir = test::scratchDir( "damaged" );
    CheckpointState c;
    c.contacts.id_pair = { 0, 1 };
    c.contacts.delta_s = c.contacts.delta_r = { 1e-3, 0, 0 };
    c.contacts.normal_prev = { 0, 0, 1 };
    c.contacts.twist = { 1e-3 };
    const std::string good = dir + "/good.h5";
    writeSnapshot( good, randomState( 4, 5 ), { 0, 0, 1, "" }, &c );
    auto damage = [&]( const std::string& name, const std::function<void( hid_t )>& edit )
    {
        const std::string path = dir + "/" + name + ".h5";
        std::filesystem::copy_file( good, path, std::filesystem::copy_options::overwrite_existing );
        hid_t file = H5Fopen( path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT );
        EXPECT_GE( file, 0 ) << path;
        edit( file );
        EXPECT_GE( H5Fclose( file ), 0 ) << path;
        return path;
    };
    auto refusal = [&]( const std::string& path )
    {
        try
        {
            readSnapshot( path, true );
        }
        catch ( const IoError& e )
        {
            return std::string( e.what() );
        }
        return std::string( "accepted" );
    };
    const auto many = damage( "many",
                              []( hid_t file )
                              {
                                  // (a handle of H5Aopen_by_name cannot be written in HDF5 1.10.8)
                                  hid_t header = H5Gopen2( file, "/header", H5P_DEFAULT );
                                  hid_t attr = H5Aopen( header, "n_particles", H5P_DEFAULT );
                                  const std::uint64_t n = std::uint64_t( 1 ) << 60;
                                  EXPECT_GE( H5Awrite( attr, H5T_NATIVE_UINT64, &n ), 0 );
                                  H5Aclose( attr );
                                  H5Gclose( header );
                              } );
    EXPECT_NE( refusal( many ).find( "has the wrong shape for 1152921504606846976 particles" ), std::string::npos )
        << refusal( many );
    // A chunked dataset of 2^50 x 3 elements never written: a small file that declares 27 PiB.
    const auto huge = damage( "huge",
                              []( hid_t file )
                              {
                                  H5Ldelete( file, "/checkpoint/contacts/delta_r", H5P_DEFAULT );
                                  const hsize_t dims[2] = { hsize_t( 1 ) << 50, 3 }, chunk[2] = { 1024, 3 };
                                  hid_t space = H5Screate_simple( 2, dims, nullptr );
                                  hid_t plist = H5Pcreate( H5P_DATASET_CREATE );
                                  H5Pset_chunk( plist, 2, chunk );
                                  hid_t d = H5Dcreate2( file, "/checkpoint/contacts/delta_r", H5T_NATIVE_DOUBLE, space,
                                                        H5P_DEFAULT, plist, H5P_DEFAULT );
                                  H5Dclose( d );
                                  H5Pclose( plist );
                                  H5Sclose( space );
                              } );
    EXPECT_NE( refusal( huge ).find( "'/checkpoint/contacts/delta_r' declares more elements than fit" ),
               std::string::npos )
        << refusal( huge );
    const auto nan = damage( "nan",
                             []( hid_t file )
                             {
                                 hid_t d = H5Dopen2( file, "/checkpoint/contacts/delta_s", H5P_DEFAULT );
                                 const double v[3] = { NAN, 0, 0 };
                                 H5Dwrite( d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v );
                                 H5Dclose( d );
                             } );
    EXPECT_NE( refusal( nan ).find( "nan.h5': dataset '/checkpoint/contacts/delta_s' holds a non-finite value" ),
               std::string::npos )
        << refusal( nan );
    const auto flat = damage( "flat",
                              []( hid_t file )
                              {
                                  H5Ldelete( file, "/checkpoint/contacts/id_pair", H5P_DEFAULT );
                                  const hsize_t dims[1] = { 3 };
                                  hid_t space = H5Screate_simple( 1, dims, nullptr );
                                  hid_t d = H5Dcreate2( file, "/checkpoint/contacts/id_pair", H5T_NATIVE_UINT64, space,
                                                        H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT );
                                  const std::uint64_t v[3] = { 0, 1, 2 };
                                  H5Dwrite( d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v );
                                  H5Dclose( d );
                                  H5Sclose( space );
                              } );
    EXPECT_NE( refusal( flat ).find( "'/checkpoint/contacts/id_pair' should be M x 2" ), std::string::npos )
        << refusal( flat );
    EXPECT_EQ( refusal( good ), "accepted" );
}

TEST( Snapshot, FailedWriteLeavesNoFileUnderTheRealName )
{
    const auto dir = test::scratchDir( "atomic" );
    const std::string path = dir + "/x.h5";
    {
        Hdf5File f( path, Hdf5File::Mode::WriteAtomic );
        f.createGroup( "/particles" );
        // Dropped without commit(), as if an exception were thrown half-way.
    }
    EXPECT_NE( access( path.c_str(), F_OK ), 0 );
    EXPECT_NE( access( ( path + ".tmp." + std::to_string( getpid() ) ).c_str(), F_OK ), 0 );
    {
        Hdf5File f( path, Hdf5File::Mode::WriteAtomic );
        f.createGroup( "/g" );
        EXPECT_NE( access( path.c_str(), F_OK ), 0 ); // not there until commit
        f.commit();
    }
    EXPECT_EQ( access( path.c_str(), F_OK ), 0 );
    EXPECT_THROW( Hdf5File( dir + "/no/such/dir/y.h5", Hdf5File::Mode::WriteAtomic ), IoError );
}

TEST( TimeSeries, AppendsFlushesAndResumes )
{
    const auto dir = test::scratchDir( "timeseries" );
    const std::string path = dir + "/diag.h5";
    std::vector<TimeSeriesColumn> cols{ { "time_s", "s", "t" }, { "energy_J", "J", "E" } };
    {
        TimeSeriesTable t( path, cols, "cfg" );
        for ( int r = 0; r < 5; ++r )
        {
            t.append( { double( r ), 10.0 * r } );
            t.flush();
        }
        EXPECT_THROW( t.append( { 1.0 } ), std::invalid_argument );
    }
    Hdf5File f( path, Hdf5File::Mode::Read );
    EXPECT_EQ( f.readDataset<double>( "/diagnostics/energy_J" ), ( std::vector<double>{ 0, 10, 20, 30, 40 } ) );
    EXPECT_EQ( f.readStringAttribute( "/diagnostics/energy_J", "unit" ), "J" );
    TimeSeriesTable resumed( path, cols, "cfg" );
    resumed.resumeFrom( 2.5 ); // a checkpoint at t = 2.5: later rows are dropped
    ASSERT_EQ( resumed.rows(), 3u );
    EXPECT_EQ( resumed.row( 2 )[1], 20.0 );
    TimeSeriesTable other( path, { { "time_s", "s", "" }, { "other", "", "" } }, "" );
    EXPECT_THROW( other.resumeFrom( 10 ), IoError );
}
