#include "InfoCommand.hpp"
#include "Subcommand.hpp"

#include "core/Hdf5File.hpp"

#include <iomanip>
#include <iostream>
#include <memory>

namespace rubble
{
void printFileInfo( const std::string& path, std::ostream& os, bool show_config )
{
    Hdf5File f( path, Hdf5File::Mode::Read );
    os << path << "\n";
    for ( const auto& a : f.attributeNames( "/" ) )
    {
        os << "  " << std::left << std::setw( 16 ) << a << " ";
        if ( a == "schema_version" )
            os << f.readAttribute<std::int64_t>( "/", a );
        else
            os << f.readStringAttribute( "/", a );
        os << "\n";
    }
    if ( f.exists( "/header" ) )
    {
        os << "  header:";
        os << std::setprecision( 10 );
        os << " time_s = " << f.readAttribute<double>( "/header", "time_s" )
           << ", step = " << f.readAttribute<std::uint64_t>( "/header", "step" )
           << ", dt_s = " << f.readAttribute<double>( "/header", "dt_s" )
           << ", n_particles = " << f.readAttribute<std::uint64_t>( "/header", "n_particles" ) << "\n";
    }
    os << "  objects:\n";
    for ( const auto& o : f.listObjects() )
    {
        os << "    " << std::left << std::setw( 40 ) << o;
        if ( f.isGroup( o ) )
        {
            os << " (group)\n";
            continue;
        }
        const std::string type = f.datasetType( o );
        os << " " << std::setw( 8 ) << type;
        const auto dims = f.datasetDims( o );
        os << " [";
        for ( std::size_t k = 0; k < dims.size(); ++k )
            os << ( k ? " x " : "" ) << dims[k];
        os << "]";
        if ( f.hasAttribute( o, "unit" ) )
        {
            const std::string unit = f.readStringAttribute( o, "unit" );
            const auto values = f.readDataset<double>( o );
            if ( !values.empty() )
                os << "  last = " << std::setprecision( 8 ) << values.back();
            if ( !unit.empty() )
                os << " " << unit;
        }
        os << "\n";
    }
    if ( show_config && f.exists( "/config" ) )
        os << "  configuration:\n" << f.readString( "/config" ) << "\n";
}

Subcommand addInfoCommand( CLI::App& app )
{
    struct Options
    {
        std::string file;
        bool config = false;
    };
    auto o = std::make_shared<Options>();
    auto* info =
        app.add_subcommand( "info", "Print what a rubble HDF5 file (snapshot, checkpoint, diagnostics) holds" );
    info->add_option( "file", o->file, "HDF5 file" )->required();
    info->add_flag( "--config", o->config, "Also print the configuration stored in the file" );
    return { info, false,
             [o]
             {
                 printFileInfo( o->file, std::cout, o->config );
                 return 0;
             } };
}
} // namespace rubble
