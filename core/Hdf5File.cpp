#include "Hdf5File.hpp"

#include "Error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sys/statvfs.h>
#include <type_traits>
#include <unistd.h>

namespace rubble
{
namespace
{
template <class T>
hid_t nativeType()
{
    if constexpr ( std::is_same_v<T, double> )
        return H5T_NATIVE_DOUBLE;
    else if constexpr ( std::is_same_v<T, float> )
        return H5T_NATIVE_FLOAT;
    else if constexpr ( std::is_same_v<T, std::int32_t> )
        return H5T_NATIVE_INT32;
    else if constexpr ( std::is_same_v<T, std::int64_t> )
        return H5T_NATIVE_INT64;
    else if constexpr ( std::is_same_v<T, std::uint64_t> )
        return H5T_NATIVE_UINT64;
    else if constexpr ( std::is_same_v<T, std::uint8_t> )
        return H5T_NATIVE_UINT8;
    else
        static_assert( sizeof( T ) == 0, "unsupported HDF5 element type" );
}

// RAII for HDF5 identifiers.
struct Handle
{
    hid_t id;
    herr_t ( *close )( hid_t );
    Handle( hid_t i, herr_t ( *c )( hid_t ) ) : id( i ), close( c ) {}
    ~Handle()
    {
        if ( id >= 0 )
            close( id );
    }
    Handle( const Handle& ) = delete;
    Handle& operator=( const Handle& ) = delete;
};

struct SilenceHdf5
{
    SilenceHdf5() { H5Eset_auto2( H5E_DEFAULT, nullptr, nullptr ); }
};
const SilenceHdf5 silence_hdf5; // we report errors ourselves, with file and object names

std::string stem( const std::string& object ) { return object.empty() ? "/" : object; }

// The operating system's reason for a failed HDF5 call, when there is one: errno as HDF5's file
// driver left it (only the codes a write or read of a file sets), and the free space of the file's
// folder when it is (nearly) full. Issue 15 item 2: a full disk must say so.
std::string osReason( int err, const std::string& path )
{
    std::string why;
    if ( err == ENOSPC || err == EDQUOT || err == EFBIG || err == EIO || err == EROFS || err == EACCES ||
         err == EPERM || err == ENOMEM )
        why = std::strerror( err );
    std::string dir = std::filesystem::path( path ).parent_path().string();
    if ( dir.empty() )
        dir = ".";
    struct statvfs fs;
    if ( statvfs( dir.c_str(), &fs ) == 0 )
    {
        const double free_bytes = double( fs.f_bavail ) * double( fs.f_frsize );
        if ( err == ENOSPC || err == EDQUOT || free_bytes < 1048576.0 )
        {
            char buf[200];
            std::snprintf( buf, sizeof buf, "%s%.4g bytes free in '%s'", why.empty() ? "" : "; ", free_bytes,
                           dir.c_str() );
            why += buf;
        }
    }
    return why.empty() ? "" : ": " + why;
}
} // namespace

Hdf5File::Hdf5File( const std::string& path, Mode mode ) : _path( path ), _mode( mode )
{
    if ( mode == Mode::Read )
    {
        if ( access( path.c_str(), R_OK ) != 0 )
            throw IoError( "cannot read '" + path + "': " + std::strerror( errno ) );
        if ( H5Fis_hdf5( path.c_str() ) <= 0 )
            throw IoError( "'" + path + "' is not an HDF5 file" );
        _file = H5Fopen( path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT );
        if ( _file < 0 )
            fail( "open", "/" );
    }
    else
    {
        _tmp_path = path + ".tmp." + std::to_string( getpid() );
        _file = H5Fcreate( _tmp_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT );
        if ( _file < 0 )
            throw IoError( "cannot create '" + _tmp_path + "' (for '" + path +
                           "'): check that the directory exists "
                           "and is writable" );
    }
}

Hdf5File::~Hdf5File()
{
    if ( _file >= 0 )
        H5Fclose( _file );
    if ( _mode == Mode::WriteAtomic && !_committed && !_tmp_path.empty() )
        std::remove( _tmp_path.c_str() );
}

void Hdf5File::commit()
{
    if ( _mode != Mode::WriteAtomic || _committed )
        return;
    if ( H5Fflush( _file, H5F_SCOPE_GLOBAL ) < 0 )
        fail( "flush", "/" );
    if ( H5Fclose( _file ) < 0 )
    {
        _file = -1;
        fail( "close", "/" );
    }
    _file = -1;
    if ( std::rename( _tmp_path.c_str(), _path.c_str() ) != 0 )
        throw IoError( "cannot rename '" + _tmp_path + "' to '" + _path + "': " + std::strerror( errno ) );
    _committed = true;
}

void Hdf5File::fail( const std::string& what, const std::string& object ) const
{
    const int err = errno;
    if ( _mode == Mode::WriteAtomic )
        throw IoError( "HDF5: cannot " + what + " '" + stem( object ) + "' in '" + _tmp_path + "'" +
                       osReason( err, _tmp_path ) + " (the temporary file of '" + _path + "', removed; '" + _path +
                       "' itself is untouched)" );
    throw IoError( "HDF5: cannot " + what + " '" + stem( object ) + "' in '" + _path + "'" + osReason( err, _path ) );
}

void Hdf5File::createGroup( const std::string& group )
{
    Handle g( H5Gcreate2( _file, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT ), H5Gclose );
    if ( g.id < 0 )
        fail( "create group", group );
}

bool Hdf5File::exists( const std::string& object ) const
{
    if ( object == "/" )
        return true;
    // Check each component so that a missing parent is not an error.
    std::size_t pos = 0;
    while ( ( pos = object.find( '/', pos + 1 ) ) != std::string::npos )
        if ( H5Lexists( _file, object.substr( 0, pos ).c_str(), H5P_DEFAULT ) <= 0 )
            return false;
    return H5Lexists( _file, object.c_str(), H5P_DEFAULT ) > 0;
}

bool Hdf5File::isGroup( const std::string& object ) const
{
    H5O_info_t info;
    if ( H5Oget_info_by_name( _file, object.c_str(), &info, H5P_DEFAULT ) < 0 )
        fail( "inspect", object );
    return info.type == H5O_TYPE_GROUP;
}

hid_t Hdf5File::createDatasetId( const std::string& name, hid_t type, const std::vector<std::uint64_t>& dims )
{
    std::vector<hsize_t> hdims( dims.begin(), dims.end() );
    Handle space( H5Screate_simple( static_cast<int>( hdims.size() ), hdims.data(), nullptr ), H5Sclose );
    if ( space.id < 0 )
        fail( "create dataspace for", name );
    const hid_t dset = H5Dcreate2( _file, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT );
    if ( dset < 0 )
        fail( "create dataset", name );
    return dset;
}

template <class T>
void Hdf5File::writeDataset( const std::string& name, const T* data, const std::vector<std::uint64_t>& dims )
{
    Handle dset( createDatasetId( name, nativeType<T>(), dims ), H5Dclose );
    std::uint64_t count = 1;
    for ( auto d : dims )
        count *= d;
    if ( count > 0 && H5Dwrite( dset.id, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data ) < 0 )
        fail( "write dataset", name );
}

template <class T>
void Hdf5File::createDataset( const std::string& name, const std::vector<std::uint64_t>& dims )
{
    Handle dset( createDatasetId( name, nativeType<T>(), dims ), H5Dclose );
}

template <class T>
void Hdf5File::writeRows( const std::string& name, std::uint64_t first, std::uint64_t rows, const T* data )
{
    if ( rows == 0 )
        return;
    Handle dset( H5Dopen2( _file, name.c_str(), H5P_DEFAULT ), H5Dclose );
    if ( dset.id < 0 )
        fail( "open dataset", name );
    Handle file_space( H5Dget_space( dset.id ), H5Sclose );
    const int rank = file_space.id < 0 ? -1 : H5Sget_simple_extent_ndims( file_space.id );
    if ( rank < 1 )
        fail( "read the shape of", name );
    std::vector<hsize_t> dims( rank );
    H5Sget_simple_extent_dims( file_space.id, dims.data(), nullptr );
    if ( first + rows > dims[0] )
        fail( "write rows " + std::to_string( first ) + ".." + std::to_string( first + rows - 1 ) + " past the " +
                  std::to_string( dims[0] ) + " rows of",
              name );
    std::vector<hsize_t> start( rank, 0 ), count( dims );
    start[0] = first;
    count[0] = rows;
    if ( H5Sselect_hyperslab( file_space.id, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr ) < 0 )
        fail( "select rows of", name );
    Handle mem_space( H5Screate_simple( rank, count.data(), nullptr ), H5Sclose );
    if ( mem_space.id < 0 || H5Dwrite( dset.id, nativeType<T>(), mem_space.id, file_space.id, H5P_DEFAULT, data ) < 0 )
        fail( "write dataset", name );
}

void Hdf5File::writeString( const std::string& name, const std::string& text )
{
    Handle type( H5Tcopy( H5T_C_S1 ), H5Tclose );
    H5Tset_size( type.id, text.empty() ? 1 : text.size() );
    H5Tset_cset( type.id, H5T_CSET_UTF8 );
    Handle space( H5Screate( H5S_SCALAR ), H5Sclose );
    Handle dset( H5Dcreate2( _file, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT ),
                 H5Dclose );
    if ( dset.id < 0 )
        fail( "create dataset", name );
    const char nul = '\0';
    if ( H5Dwrite( dset.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.empty() ? &nul : text.data() ) < 0 )
        fail( "write dataset", name );
}

std::vector<std::uint64_t> Hdf5File::datasetDims( const std::string& name ) const
{
    Handle dset( H5Dopen2( _file, name.c_str(), H5P_DEFAULT ), H5Dclose );
    if ( dset.id < 0 )
        fail( "open dataset", name );
    Handle space( H5Dget_space( dset.id ), H5Sclose );
    const int rank = H5Sget_simple_extent_ndims( space.id );
    if ( rank < 0 )
        fail( "read the shape of", name );
    std::vector<hsize_t> dims( rank );
    H5Sget_simple_extent_dims( space.id, dims.data(), nullptr );
    return std::vector<std::uint64_t>( dims.begin(), dims.end() );
}

std::string Hdf5File::datasetType( const std::string& name ) const
{
    Handle dset( H5Dopen2( _file, name.c_str(), H5P_DEFAULT ), H5Dclose );
    if ( dset.id < 0 )
        fail( "open dataset", name );
    Handle type( H5Dget_type( dset.id ), H5Tclose );
    const auto cls = H5Tget_class( type.id );
    const auto size = H5Tget_size( type.id );
    if ( cls == H5T_STRING )
        return "string";
    if ( cls == H5T_FLOAT )
        return "float" + std::to_string( 8 * size );
    if ( cls == H5T_INTEGER )
        return std::string( H5Tget_sign( type.id ) == H5T_SGN_NONE ? "uint" : "int" ) + std::to_string( 8 * size );
    return "other";
}

template <class T>
std::vector<T> Hdf5File::readDataset( const std::string& name, std::vector<std::uint64_t>* dims_out ) const
{
    if ( !exists( name ) )
        throw IoError( "'" + _path + "' has no dataset '" + name + "'" );
    const auto dims = datasetDims( name );
    // A damaged or hostile file may declare a shape far beyond its bytes (a dataset's storage may
    // be unwritten): refuse what cannot fit in this machine's memory instead of std::bad_alloc.
    const long pages = ::sysconf( _SC_PHYS_PAGES ), page = ::sysconf( _SC_PAGE_SIZE );
    const std::uint64_t memory = pages > 0 && page > 0 ? std::uint64_t( pages ) * std::uint64_t( page ) : 0;
    const std::uint64_t limit = ( memory > 0 ? memory : std::uint64_t( 1 ) << 40 ) / sizeof( T );
    std::uint64_t count = 1;
    for ( auto d : dims )
    {
        if ( d != 0 && count > limit / d )
            throw IoError( "'" + _path + "': dataset '" + name +
                           "' declares more elements than fit in this machine's " + std::to_string( memory >> 20 ) +
                           " MiB of memory (a damaged file?)" );
        count *= d;
    }
    std::vector<T> out( count );
    Handle dset( H5Dopen2( _file, name.c_str(), H5P_DEFAULT ), H5Dclose );
    if ( count > 0 && H5Dread( dset.id, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data() ) < 0 )
        fail( "read dataset", name );
    if ( dims_out )
        *dims_out = dims;
    return out;
}

std::string Hdf5File::readString( const std::string& name ) const
{
    if ( !exists( name ) )
        throw IoError( "'" + _path + "' has no dataset '" + name + "'" );
    Handle dset( H5Dopen2( _file, name.c_str(), H5P_DEFAULT ), H5Dclose );
    Handle type( H5Dget_type( dset.id ), H5Tclose );
    if ( H5Tget_class( type.id ) != H5T_STRING || H5Tis_variable_str( type.id ) > 0 )
        fail( "read (not a fixed-length string)", name );
    std::string text( H5Tget_size( type.id ), '\0' );
    if ( H5Dread( dset.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data() ) < 0 )
        fail( "read dataset", name );
    while ( !text.empty() && text.back() == '\0' )
        text.pop_back();
    return text;
}

template <class T>
void Hdf5File::writeAttribute( const std::string& object, const std::string& name, const T& value )
{
    Handle space( H5Screate( H5S_SCALAR ), H5Sclose );
    Handle attr( H5Acreate_by_name( _file, object.c_str(), name.c_str(), nativeType<T>(), space.id, H5P_DEFAULT,
                                    H5P_DEFAULT, H5P_DEFAULT ),
                 H5Aclose );
    if ( attr.id < 0 || H5Awrite( attr.id, nativeType<T>(), &value ) < 0 )
        fail( "write attribute '" + name + "' of", object );
}

void Hdf5File::writeAttribute( const std::string& object, const std::string& name, const std::string& value )
{
    Handle type( H5Tcopy( H5T_C_S1 ), H5Tclose );
    H5Tset_size( type.id, value.empty() ? 1 : value.size() );
    H5Tset_cset( type.id, H5T_CSET_UTF8 );
    Handle space( H5Screate( H5S_SCALAR ), H5Sclose );
    Handle attr( H5Acreate_by_name( _file, object.c_str(), name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT,
                                    H5P_DEFAULT ),
                 H5Aclose );
    const char nul = '\0';
    if ( attr.id < 0 || H5Awrite( attr.id, type.id, value.empty() ? &nul : value.data() ) < 0 )
        fail( "write attribute '" + name + "' of", object );
}

bool Hdf5File::hasAttribute( const std::string& object, const std::string& name ) const
{
    return exists( object ) && H5Aexists_by_name( _file, object.c_str(), name.c_str(), H5P_DEFAULT ) > 0;
}

template <class T>
T Hdf5File::readAttribute( const std::string& object, const std::string& name ) const
{
    if ( !hasAttribute( object, name ) )
        throw IoError( "'" + _path + "': '" + stem( object ) + "' has no attribute '" + name + "'" );
    Handle attr( H5Aopen_by_name( _file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT ), H5Aclose );
    T value{};
    if ( attr.id < 0 || H5Aread( attr.id, nativeType<T>(), &value ) < 0 )
        fail( "read attribute '" + name + "' of", object );
    return value;
}

std::string Hdf5File::readStringAttribute( const std::string& object, const std::string& name ) const
{
    if ( !hasAttribute( object, name ) )
        throw IoError( "'" + _path + "': '" + stem( object ) + "' has no attribute '" + name + "'" );
    Handle attr( H5Aopen_by_name( _file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT ), H5Aclose );
    Handle type( H5Aget_type( attr.id ), H5Tclose );
    if ( H5Tget_class( type.id ) != H5T_STRING )
        fail( "read string attribute '" + name + "' of", object );
    if ( H5Tis_variable_str( type.id ) > 0 )
    {
        char* s = nullptr;
        if ( H5Aread( attr.id, type.id, &s ) < 0 )
            fail( "read attribute '" + name + "' of", object );
        std::string out = s ? s : "";
        H5free_memory( s );
        return out;
    }
    std::string text( H5Tget_size( type.id ), '\0' );
    if ( H5Aread( attr.id, type.id, text.data() ) < 0 )
        fail( "read attribute '" + name + "' of", object );
    while ( !text.empty() && text.back() == '\0' )
        text.pop_back();
    return text;
}

std::vector<std::string> Hdf5File::attributeNames( const std::string& object ) const
{
    std::vector<std::string> names;
    auto cb = []( hid_t, const char* n, const H5A_info_t*, void* data ) -> herr_t
    {
        static_cast<std::vector<std::string>*>( data )->push_back( n );
        return 0;
    };
    if ( H5Aiterate_by_name( _file, object.c_str(), H5_INDEX_NAME, H5_ITER_INC, nullptr, cb, &names, H5P_DEFAULT ) < 0 )
        fail( "list attributes of", object );
    return names;
}

std::vector<std::string> Hdf5File::listObjects() const
{
    std::vector<std::string> names;
    auto cb = []( hid_t, const char* n, const H5O_info_t*, void* data ) -> herr_t
    {
        if ( std::strcmp( n, "." ) != 0 )
            static_cast<std::vector<std::string>*>( data )->push_back( std::string( "/" ) + n );
        return 0;
    };
    if ( H5Ovisit( _file, H5_INDEX_NAME, H5_ITER_INC, cb, &names ) < 0 )
        fail( "list objects of", "/" );
    return names;
}

void writeTextFileAtomic( const std::string& path, const std::string& text )
{
    const std::string tmp = path + ".tmp." + std::to_string( getpid() );
    {
        std::ofstream out( tmp, std::ios::binary | std::ios::trunc );
        if ( !out )
            throw IoError( "cannot create '" + tmp + "' (for '" + path + "')" );
        out << text;
        out.flush();
        if ( !out )
            throw IoError( "cannot write '" + tmp + "'" );
    }
    if ( std::rename( tmp.c_str(), path.c_str() ) != 0 )
        throw IoError( "cannot rename '" + tmp + "' to '" + path + "': " + std::strerror( errno ) );
}

// Explicit instantiations for the element types rubble stores.
#define RUBBLE_HDF5_INSTANTIATE( T )                                                                                   \
    template void Hdf5File::writeDataset<T>( const std::string&, const T*, const std::vector<std::uint64_t>& );        \
    template void Hdf5File::createDataset<T>( const std::string&, const std::vector<std::uint64_t>& );                 \
    template void Hdf5File::writeRows<T>( const std::string&, std::uint64_t, std::uint64_t, const T* );                \
    template std::vector<T> Hdf5File::readDataset<T>( const std::string&, std::vector<std::uint64_t>* ) const;         \
    template void Hdf5File::writeAttribute<T>( const std::string&, const std::string&, const T& );                     \
    template T Hdf5File::readAttribute<T>( const std::string&, const std::string& ) const;
RUBBLE_HDF5_INSTANTIATE( double )
RUBBLE_HDF5_INSTANTIATE( std::int32_t )
RUBBLE_HDF5_INSTANTIATE( std::int64_t )
RUBBLE_HDF5_INSTANTIATE( std::uint64_t )
RUBBLE_HDF5_INSTANTIATE( std::uint8_t )
#undef RUBBLE_HDF5_INSTANTIATE
} // namespace rubble
