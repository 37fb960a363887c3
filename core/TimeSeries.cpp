#include "TimeSeries.hpp"

#include "Error.hpp"
#include "Hdf5File.hpp"
#include "Snapshot.hpp"

#include <rubble/Version.hpp>

#include <unistd.h>

namespace rubble
{
TimeSeriesTable::TimeSeriesTable( std::string path, std::vector<TimeSeriesColumn> columns, std::string config_toml )
    : _path( std::move( path ) ), _columns( std::move( columns ) ), _config( std::move( config_toml ) )
{
    if ( _columns.empty() )
        throw std::invalid_argument( "TimeSeriesTable needs at least one column" );
}

void TimeSeriesTable::resumeFrom( double t_max )
{
    _rows.clear();
    if ( access( _path.c_str(), F_OK ) != 0 )
        return;
    Hdf5File f( _path, Hdf5File::Mode::Read );
    std::vector<std::vector<double>> cols;
    for ( const auto& c : _columns )
    {
        const std::string name = "/diagnostics/" + c.name;
        if ( !f.exists( name ) )
            throw IoError( "'" + _path + "' has no column '" + c.name +
                           "': it was written by another rubble version or job; move it away to start a new table" );
        cols.push_back( f.readDataset<double>( name ) );
    }
    for ( std::size_t r = 0; r < cols[0].size() && cols[0][r] <= t_max; ++r )
    {
        std::vector<double> row;
        for ( const auto& c : cols )
            row.push_back( r < c.size() ? c[r] : 0.0 );
        _rows.push_back( std::move( row ) );
    }
}

std::size_t TimeSeriesTable::columnIndex( const std::string& name ) const
{
    for ( std::size_t k = 0; k < _columns.size(); ++k )
        if ( _columns[k].name == name )
            return k;
    return _columns.size();
}

void TimeSeriesTable::append( const std::vector<double>& row )
{
    if ( row.size() != _columns.size() )
        throw std::invalid_argument( "TimeSeriesTable::append: row has " + std::to_string( row.size() ) +
                                     " values for " + std::to_string( _columns.size() ) + " columns" );
    _rows.push_back( row );
}

void TimeSeriesTable::flush() const
{
    Hdf5File f( _path, Hdf5File::Mode::WriteAtomic );
    f.writeAttribute( "/", "format", "rubble" );
    f.writeAttribute( "/", "schema_version", kSnapshotSchemaVersion );
    f.writeAttribute( "/", "file_kind", "timeseries" );
    f.writeAttribute( "/", "code_version", kVersion );
    f.writeString( "/config", _config );
    f.createGroup( "/diagnostics" );
    std::vector<double> col( _rows.size() );
    for ( std::size_t c = 0; c < _columns.size(); ++c )
    {
        for ( std::size_t r = 0; r < _rows.size(); ++r )
            col[r] = _rows[r][c];
        const std::string name = "/diagnostics/" + _columns[c].name;
        f.writeDataset( name, col, { col.size() } );
        f.writeAttribute( name, "unit", _columns[c].unit );
        f.writeAttribute( name, "doc", _columns[c].doc );
    }
    f.commit();
}
} // namespace rubble
