#include "Snapshot.hpp"

#include "Error.hpp"
#include "Hdf5File.hpp"

#include <rubble/Version.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace rubble
{
namespace
{
template <class T>
const char* xdmfNumberType()
{
    if constexpr ( std::is_floating_point_v<T> )
        return "Float";
    else if constexpr ( std::is_unsigned_v<T> )
        return "UInt";
    else
        return "Int";
}

std::string stripH5( const std::string& path )
{
    if ( path.size() > 3 && path.compare( path.size() - 3, 3, ".h5" ) == 0 )
        return path.substr( 0, path.size() - 3 );
    return path;
}

std::string baseName( const std::string& path )
{
    const auto slash = path.rfind( '/' );
    return slash == std::string::npos ? path : path.substr( slash + 1 );
}

void writeVec3Table( Hdf5File& f, const std::string& name, const std::vector<double>& v )
{
    f.writeDataset( name, v, { v.size() / 3, 3 } );
}

bool allFinite( const std::vector<double>& v )
{
    return std::all_of( v.begin(), v.end(), []( double x ) { return std::isfinite( x ); } );
}

IoError nonFinite( const Hdf5File& f, const std::string& name )
{
    return IoError( "'" + f.path() + "': dataset '" + name + "' holds a non-finite value (a damaged checkpoint)" );
}

std::vector<double> readVec3Table( const Hdf5File& f, const std::string& name, std::size_t rows )
{
    std::vector<std::uint64_t> dims;
    auto v = f.readDataset<double>( name, &dims );
    if ( dims.size() != 2 || dims[0] != rows || dims[1] != 3 )
        throw IoError( "'" + f.path() + "': dataset '" + name + "' should be " + std::to_string( rows ) + " x 3" );
    if ( !allFinite( v ) ) // a restart from it would only fail a step later, blaming the time step
        throw nonFinite( f, name );
    return v;
}

// The twisting springs of a table in the file: `twist` (M, exact: a restart reads it) and `delta_t`
// (M x 3, twist x normal_prev: the spring as a vector, for readers of the file).
void writeTwist( Hdf5File& f, const std::string& group, const std::vector<double>& twist,
                 const std::vector<double>& normal_prev, std::size_t rows )
{
    std::vector<double> delta_t( 3 * rows );
    for ( std::size_t k = 0; k < 3 * rows; ++k )
        delta_t[k] = twist[k / 3] * normal_prev[k];
    writeVec3Table( f, group + "/delta_t", delta_t );
    if ( rows > 0 )
        f.writeDataset( group + "/twist", twist, { rows } );
}

// The pair history of a checkpoint from its blocks (the same datasets as writeVec3Table/writeTwist
// write from a whole table), kBlockRows rows at a time.
void writePairBlocks( Hdf5File& f, const std::string& group, const PairHistoryBlocks& b )
{
    constexpr std::size_t kBlockRows = 1 << 16;
    const std::uint64_t n = b.rows;
    f.createDataset<std::uint64_t>( group + "/id_pair", { n, 2 } );
    for ( const char* name : { "/delta_s", "/delta_r", "/normal_prev", "/delta_t" } )
        f.createDataset<double>( group + name, { n, 3 } );
    f.createDataset<double>( group + "/twist", { n } );
    PairHistoryTable block;
    std::vector<double> delta_t;
    for ( std::size_t first = 0; first < n; first += kBlockRows )
    {
        const std::size_t count = std::min<std::size_t>( kBlockRows, n - first );
        block = PairHistoryTable();
        b.fill( first, count, block );
        if ( block.size() != count || !block.columnsAgree() )
            throw IoError( "'" + f.path() + "': not written: a block of the contact history holds " +
                           std::to_string( block.size() ) + " rows, not " + std::to_string( count ) +
                           " (an internal error)" );
        delta_t.resize( 3 * count );
        for ( std::size_t k = 0; k < 3 * count; ++k )
            delta_t[k] = block.twist[k / 3] * block.normal_prev[k];
        f.writeRows( group + "/id_pair", first, count, block.id_pair.data() );
        f.writeRows( group + "/delta_s", first, count, block.delta_s.data() );
        f.writeRows( group + "/delta_r", first, count, block.delta_r.data() );
        f.writeRows( group + "/normal_prev", first, count, block.normal_prev.data() );
        f.writeRows( group + "/delta_t", first, count, delta_t.data() );
        f.writeRows( group + "/twist", first, count, block.twist.data() );
    }
}

// The twisting angles: `twist` where the file has it, else (checkpoints before 2026-12-21 hold only
// delta_t, M x 3) delta_t . normal_prev.
std::vector<double> readTwist( const Hdf5File& f, const std::string& group, const std::vector<double>& normal_prev,
                               std::size_t rows )
{
    const std::string name = group + "/twist";
    if ( !f.exists( name ) )
    {
        const auto delta_t = readVec3Table( f, group + "/delta_t", rows );
        std::vector<double> twist( rows );
        for ( std::size_t k = 0; k < rows; ++k )
            twist[k] = delta_t[3 * k] * normal_prev[3 * k] + delta_t[3 * k + 1] * normal_prev[3 * k + 1] +
                       delta_t[3 * k + 2] * normal_prev[3 * k + 2];
        if ( !allFinite( twist ) ) // (finite factors, an overflowing product)
            throw nonFinite( f, group + "/delta_t" );
        return twist;
    }
    std::vector<std::uint64_t> dims;
    auto v = f.readDataset<double>( name, &dims );
    if ( dims.size() != 1 || dims[0] != rows )
        throw IoError( "'" + f.path() + "': dataset '" + name + "' should hold " + std::to_string( rows ) +
                       " values (one per contact)" );
    if ( !allFinite( v ) )
        throw nonFinite( f, name );
    return v;
}
} // namespace

namespace
{
// One <Grid> of particles: positions as a Polyvertex geometry, every other field as an attribute.
void writeXdmfGrid( std::ostream& os, const XdmfEntry& e, const std::string& indent )
{
    const std::size_t n = e.n_particles;
    os << std::setprecision( 17 );
    os << indent << "<Grid Name=\"particles\" GridType=\"Uniform\">\n"
       << indent << " <Time Value=\"" << e.time_s << "\"/>\n"
       << indent << " <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
       << indent << " <Geometry GeometryType=\"XYZ\">\n"
       << indent << "  <DataItem Dimensions=\"" << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
       << e.h5_name << ":/particles/position</DataItem>\n"
       << indent << " </Geometry>\n";
    const HostState fields; // only for the field list and element types
    fields.forEachField(
        [&]( const char* name, auto& view )
        {
            using V = std::decay_t<decltype( view )>;
            using T = typename V::non_const_value_type;
            if ( std::string( name ) == "position" )
                return;
            const bool vec = V::rank == 2;
            os << indent << " <Attribute Name=\"" << name << "\" AttributeType=\"" << ( vec ? "Vector" : "Scalar" )
               << "\" Center=\"Node\">\n"
               << indent << "  <DataItem Dimensions=\"" << n << ( vec ? " 3" : "" ) << "\" NumberType=\""
               << xdmfNumberType<T>() << "\" Precision=\"" << sizeof( T ) << "\" Format=\"HDF\">" << e.h5_name
               << ":/particles/" << name << "</DataItem>\n"
               << indent << " </Attribute>\n";
        } );
    if ( e.analysis )
        for ( const auto& a : kAnalysisFields )
        {
            const char* type = a.components == 9 ? "Tensor" : "Scalar";
            os << indent << " <Attribute Name=\"" << a.name << "\" AttributeType=\"" << type << "\" Center=\"Node\">\n"
               << indent << "  <DataItem Dimensions=\"" << n << ( a.components == 9 ? " 9" : "" ) << "\" NumberType=\""
               << ( a.is_integer ? "Int" : "Float" ) << "\" Precision=\"" << ( a.is_integer ? 4 : 8 )
               << "\" Format=\"HDF\">" << e.h5_name << ":/analysis/" << a.name << "</DataItem>\n"
               << indent << " </Attribute>\n";
        }
    os << indent << "</Grid>\n";
}
} // namespace

bool hasAnalysisFields( const Hdf5File& f )
{
    return std::all_of( kAnalysisFields.begin(), kAnalysisFields.end(),
                        [&]( const AnalysisField& a ) { return f.exists( std::string( "/analysis/" ) + a.name ); } );
}

XdmfEntry xdmfEntryFor( const std::string& snapshot )
{
    const Hdf5File f( snapshot, Hdf5File::Mode::Read );
    return { baseName( snapshot ), f.readAttribute<double>( "/header", "time_s" ),
             static_cast<std::size_t>( f.readAttribute<std::uint64_t>( "/header", "n_particles" ) ),
             hasAnalysisFields( f ) };
}

std::string xdmfForSnapshot( const std::string& h5_name, const HostState& particles, double time_s, bool analysis )
{
    std::ostringstream os;
    os << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
    writeXdmfGrid( os, { h5_name, time_s, particles.numOwned(), analysis }, "  " );
    os << " </Domain>\n</Xdmf>\n";
    return os.str();
}

std::string xdmfCollection( const std::vector<XdmfEntry>& entries )
{
    std::ostringstream os;
    os << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
       << "  <Grid Name=\"rubble\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for ( const auto& e : entries )
        writeXdmfGrid( os, e, "   " );
    os << "  </Grid>\n </Domain>\n</Xdmf>\n";
    return os.str();
}

XdmfEntry writeSnapshot( const std::string& path, const HostState& particles, const RunMetadata& meta,
                         const CheckpointState* checkpoint, const std::function<void( Hdf5File& )>& extra )
{
    const std::uint64_t n = particles.numOwned();
    if ( checkpoint && ( !checkpoint->contacts.columnsAgree() || !checkpoint->walls.columnsAgree() ) )
        throw IoError( "'" + path +
                       "': not written: a contact-history table's columns differ in length "
                       "(an internal error)" );
    bool analysis = false;
    {
        Hdf5File f( path, Hdf5File::Mode::WriteAtomic );
        f.writeAttribute( "/", "format", "rubble" );
        f.writeAttribute( "/", "schema_version", kSnapshotSchemaVersion );
        f.writeAttribute( "/", "file_kind", checkpoint ? "checkpoint" : "snapshot" );
        f.writeAttribute( "/", "code_version", kVersion );
        f.writeAttribute( "/", "git_describe", kGitDescribe );
        f.createGroup( "/header" );
        f.writeAttribute( "/header", "time_s", meta.time_s );
        f.writeAttribute( "/header", "step", meta.step );
        f.writeAttribute( "/header", "dt_s", meta.dt_s );
        f.writeAttribute( "/header", "n_particles", n );
        f.writeString( "/config", meta.config_toml );
        f.createGroup( "/particles" );
        particles.forEachField(
            [&]( const char* name, auto& view )
            {
                using V = std::decay_t<decltype( view )>;
                using T = typename V::non_const_value_type;
                std::vector<std::uint64_t> dims{ n };
                if constexpr ( V::rank == 2 )
                    dims.push_back( 3 );
                f.writeDataset<T>( std::string( "/particles/" ) + name, view.data(), dims );
            } );
        if ( checkpoint )
        {
            const auto& c = *checkpoint;
            f.createGroup( "/checkpoint" );
            f.writeDataset( "/checkpoint/rng_state", c.rng_state.data(), { 4 } );
            f.createGroup( "/checkpoint/contacts" );
            if ( c.contact_blocks.active() && c.contact_blocks.rows > 0 )
                writePairBlocks( f, "/checkpoint/contacts", c.contact_blocks );
            else
            {
                f.writeDataset( "/checkpoint/contacts/id_pair", c.contacts.id_pair, { c.contacts.size(), 2 } );
                writeVec3Table( f, "/checkpoint/contacts/delta_s", c.contacts.delta_s );
                writeVec3Table( f, "/checkpoint/contacts/delta_r", c.contacts.delta_r );
                writeVec3Table( f, "/checkpoint/contacts/normal_prev", c.contacts.normal_prev );
                writeTwist( f, "/checkpoint/contacts", c.contacts.twist, c.contacts.normal_prev, c.contacts.size() );
            }
            f.createGroup( "/checkpoint/walls" );
            f.writeDataset( "/checkpoint/walls/wall_index", c.walls.wall_index, { c.walls.size() } );
            f.writeDataset( "/checkpoint/walls/particle_id", c.walls.particle_id, { c.walls.size() } );
            writeVec3Table( f, "/checkpoint/walls/delta_s", c.walls.delta_s );
            writeVec3Table( f, "/checkpoint/walls/delta_r", c.walls.delta_r );
            writeVec3Table( f, "/checkpoint/walls/normal_prev", c.walls.normal_prev );
            writeTwist( f, "/checkpoint/walls", c.walls.twist, c.walls.normal_prev, c.walls.size() );
            f.createGroup( "/checkpoint/modules" );
            for ( const auto& [name, values] : c.modules )
                f.writeDataset( "/checkpoint/modules/" + name, values, { values.size() } );
        }
        if ( extra )
            extra( f );
        analysis = hasAnalysisFields( f );
        f.commit();
    }
    const XdmfEntry entry{ baseName( path ), meta.time_s, static_cast<std::size_t>( n ), analysis };
    writeTextFileAtomic( stripH5( path ) + ".xmf",
                         xdmfForSnapshot( entry.h5_name, particles, entry.time_s, entry.analysis ) );
    return entry;
}

SnapshotData readSnapshot( const std::string& path, bool require_checkpoint )
{
    Hdf5File f( path, Hdf5File::Mode::Read );
    if ( !f.hasAttribute( "/", "format" ) || f.readStringAttribute( "/", "format" ) != "rubble" )
        throw IoError( "'" + path + "' is an HDF5 file but not a rubble snapshot (no format=\"rubble\" attribute)" );
    const auto version = f.readAttribute<std::int64_t>( "/", "schema_version" );
    if ( version != kSnapshotSchemaVersion )
        throw IoError( "'" + path + "' was written with snapshot schema version " + std::to_string( version ) +
                       " (by rubble " + f.readStringAttribute( "/", "code_version" ) + "); this rubble (" + kVersion +
                       ") reads schema version " + std::to_string( kSnapshotSchemaVersion ) +
                       " only. Continue the run with the rubble version that wrote it." );
    SnapshotData out;
    out.is_checkpoint = f.readStringAttribute( "/", "file_kind" ) == "checkpoint";
    if ( require_checkpoint && !out.is_checkpoint )
        throw IoError( "'" + path +
                       "' is a snapshot, not a checkpoint: it lacks contact history and the other "
                       "state a restart needs (use a checkpoint_*.h5 file, or start a new run from it with "
                       "initial.kind = \"file\")" );
    out.meta.time_s = f.readAttribute<double>( "/header", "time_s" );
    out.meta.step = f.readAttribute<std::uint64_t>( "/header", "step" );
    out.meta.dt_s = f.readAttribute<double>( "/header", "dt_s" );
    out.meta.config_toml = f.readString( "/config" );
    const auto n = f.readAttribute<std::uint64_t>( "/header", "n_particles" );
    // Every field's shape is checked before anything is allocated for n particles (n is only an
    // attribute: a damaged file may claim any count).
    const auto shape_error = [&]( const std::string& dname )
    {
        return IoError( "'" + path + "': dataset '" + dname + "' has the wrong shape for " + std::to_string( n ) +
                        " particles (/header n_particles)" );
    };
    out.particles.forEachField(
        [&]( const char* name, auto& view )
        {
            using V = std::decay_t<decltype( view )>;
            const std::string dname = std::string( "/particles/" ) + name;
            if ( !f.exists( dname ) )
                throw IoError( "'" + path + "' has no dataset '" + dname + "'" );
            const auto dims = f.datasetDims( dname );
            if ( dims.size() != V::rank || dims[0] != n || ( V::rank == 2 && dims[1] != 3 ) )
                throw shape_error( dname );
        } );
    out.particles.resize( Index( n ) );
    out.particles.forEachField(
        [&]( const char* name, auto& view )
        {
            using V = std::decay_t<decltype( view )>;
            using T = typename V::non_const_value_type;
            const std::string dname = std::string( "/particles/" ) + name;
            std::vector<std::uint64_t> dims;
            const auto data = f.readDataset<T>( dname, &dims );
            const std::size_t cols = V::rank == 2 ? 3 : 1;
            if ( data.size() != n * cols )
                throw shape_error( dname );
            std::copy( data.begin(), data.end(), view.data() );
        } );
    if ( out.is_checkpoint )
    {
        auto& c = out.checkpoint;
        const auto rng = f.readDataset<std::uint64_t>( "/checkpoint/rng_state" );
        if ( rng.size() != 4 )
            throw IoError( "'" + path + "': /checkpoint/rng_state must hold 4 values" );
        std::copy( rng.begin(), rng.end(), c.rng_state.begin() );
        std::vector<std::uint64_t> pair_dims;
        c.contacts.id_pair = f.readDataset<std::uint64_t>( "/checkpoint/contacts/id_pair", &pair_dims );
        if ( pair_dims.size() != 2 || pair_dims[1] != 2 )
            throw IoError( "'" + path +
                           "': dataset '/checkpoint/contacts/id_pair' should be M x 2 (one row per contact)" );
        const std::size_t m = c.contacts.size();
        c.contacts.delta_s = readVec3Table( f, "/checkpoint/contacts/delta_s", m );
        c.contacts.delta_r = readVec3Table( f, "/checkpoint/contacts/delta_r", m );
        c.contacts.normal_prev = readVec3Table( f, "/checkpoint/contacts/normal_prev", m );
        c.contacts.twist = readTwist( f, "/checkpoint/contacts", c.contacts.normal_prev, m );
        c.walls.wall_index = f.readDataset<std::uint64_t>( "/checkpoint/walls/wall_index" );
        c.walls.particle_id = f.readDataset<std::uint64_t>( "/checkpoint/walls/particle_id" );
        const std::size_t w = c.walls.size();
        if ( c.walls.wall_index.size() != w )
            throw IoError( "'" + path + "': /checkpoint/walls/wall_index and particle_id differ in length (" +
                           std::to_string( c.walls.wall_index.size() ) + " and " + std::to_string( w ) + ")" );
        c.walls.delta_s = readVec3Table( f, "/checkpoint/walls/delta_s", w );
        c.walls.delta_r = readVec3Table( f, "/checkpoint/walls/delta_r", w );
        c.walls.normal_prev = readVec3Table( f, "/checkpoint/walls/normal_prev", w );
        c.walls.twist = readTwist( f, "/checkpoint/walls", c.walls.normal_prev, w );
        for ( const auto& object : f.listObjects() )
            if ( object.rfind( "/checkpoint/modules/", 0 ) == 0 )
                c.modules[object.substr( 20 )] = f.readDataset<double>( object );
        for ( const auto& [name, values] : c.modules )
            if ( !allFinite( values ) )
                throw nonFinite( f, "/checkpoint/modules/" + name );
    }
    return out;
}

void validateParticles( const HostState& h, const std::string& path )
{
    const Index n = h.numOwned();
    auto bad = [&]( Index i, const std::string& what )
    {
        throw InputError( "particle file '" + path + "': particle " + std::to_string( i ) + " (id " +
                          std::to_string( h.id( i ) ) + ") " + what );
    };
    for ( Index i = 0; i < n; ++i )
    {
        for ( int d = 0; d < 3; ++d )
            if ( !std::isfinite( h.x( i, d ) ) || !std::isfinite( h.v( i, d ) ) || !std::isfinite( h.omega( i, d ) ) )
                bad( i, "has a non-finite position, velocity or spin" );
        if ( !( h.radius( i ) > 0 ) || !std::isfinite( h.radius( i ) ) )
            bad( i, "has radius " + std::to_string( h.radius( i ) ) + " m; accepted: finite and > 0" );
        if ( !( h.mass( i ) > 0 ) || !std::isfinite( h.mass( i ) ) )
            bad( i, "has mass " + std::to_string( h.mass( i ) ) + " kg; accepted: finite and > 0" );
        if ( !( h.inertia( i ) > 0 ) || !std::isfinite( h.inertia( i ) ) )
            bad( i, "has moment of inertia " + std::to_string( h.inertia( i ) ) + " kg m^2; accepted: finite and > 0" );
    }
    std::vector<Index> order( n );
    for ( Index i = 0; i < n; ++i )
        order[i] = i;
    std::sort( order.begin(), order.end(), [&]( Index a, Index b ) { return h.id( a ) < h.id( b ); } );
    for ( Index k = 1; k < n; ++k )
        if ( h.id( order[k] ) == h.id( order[k - 1] ) )
            bad( order[k], "has the same id as particle " + std::to_string( order[k - 1] ) + "; ids must be unique" );
    // Coincident centres (lexicographic order brings exact duplicates together).
    std::sort( order.begin(), order.end(),
               [&]( Index a, Index b )
               {
                   for ( int d = 0; d < 3; ++d )
                       if ( h.x( a, d ) != h.x( b, d ) )
                           return h.x( a, d ) < h.x( b, d );
                   return a < b;
               } );
    for ( Index k = 1; k < n; ++k )
        if ( h.x( order[k], 0 ) == h.x( order[k - 1], 0 ) && h.x( order[k], 1 ) == h.x( order[k - 1], 1 ) &&
             h.x( order[k], 2 ) == h.x( order[k - 1], 2 ) )
            bad( order[k], "is at the same position as particle " + std::to_string( order[k - 1] ) );
}

HostState readParticleFile( const std::string& path )
{
    SnapshotData data = readSnapshot( path );
    validateParticles( data.particles, path );
    return std::move( data.particles );
}
} // namespace rubble
