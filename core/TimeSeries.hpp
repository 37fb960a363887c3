#pragma once
// An appendable table of diagnostics (one row per output interval), stored in HDF5 as one 1-D
// float64 dataset per column under /diagnostics (attribute "unit" on each), so that
// `h5py.File(p)["diagnostics/time_s"][:]` just works. Every flush rewrites the file atomically, so
// a crash leaves the last complete table; on restart the rows after the checkpoint are dropped.
#include <string>
#include <vector>

namespace rubble
{
struct TimeSeriesColumn
{
    std::string name; // unit in the name where there is one: "time_s", "kinetic_energy_J"
    std::string unit; // "s", "J", "" (dimensionless)
    std::string doc;
};

class TimeSeriesTable
{
  public:
    TimeSeriesTable( std::string path, std::vector<TimeSeriesColumn> columns, std::string config_toml );

    // Loads the rows of an existing file with the same columns whose time (column 0) is <= t_max,
    // so that a restarted run continues the table where its checkpoint was written.
    void resumeFrom( double t_max );

    void append( const std::vector<double>& row );
    void flush() const; // atomic rewrite
    std::size_t rows() const { return _rows.size(); }
    const std::vector<TimeSeriesColumn>& columns() const { return _columns; }
    // The index of the column named `name`; columns().size() where there is none.
    std::size_t columnIndex( const std::string& name ) const;
    const std::vector<double>& row( std::size_t i ) const { return _rows[i]; }

  private:
    std::string _path;
    std::vector<TimeSeriesColumn> _columns;
    std::string _config;
    std::vector<std::vector<double>> _rows;
};
} // namespace rubble
