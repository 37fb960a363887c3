#include "Config.hpp"
#include "TomlPrescan.hpp"

#include "Error.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace rubble
{
namespace
{
const ConfigKey* findKey( const std::string& name )
{
    for ( const auto& k : configSchema() )
        if ( k.name == name )
            return &k;
    return nullptr;
}

std::string where( const std::string& source, const toml::source_region& region )
{
    std::ostringstream os;
    os << source;
    if ( region.begin.line > 0 )
        os << ":" << region.begin.line;
    return os.str();
}

std::string nodeText( const toml::node& node )
{
    std::ostringstream os;
    if ( auto s = node.as_string() )
        os << '"' << s->get() << '"';
    else if ( node.is_table() )
        os << "a table";
    else if ( node.is_array() )
        os << "an array";
    else
        node.visit( [&]( auto&& n ) { os << n; } );
    return os.str();
}

bool inRange( const ConfigKey& k, double v )
{
    if ( !std::isfinite( v ) ) // nan, inf: never a usable value (a range "[0, inf)" excludes inf)
        return false;
    if ( k.min_exclusive ? !( v > k.min ) : !( v >= k.min ) )
        return false;
    return v <= k.max;
}

// Converts one TOML value to the key's type, or throws a message naming file, line, key and value.
ConfigValue convert( const ConfigKey& k, const toml::node& node, const std::string& at )
{
    auto typeError = [&]()
    {
        return InputError( at + ": key '" + k.name + "' must be " + configTypeName( k.type ) +
                           ( k.unit.empty() ? "" : " (" + k.unit + ")" ) + ", got " + nodeText( node ) +
                           "; accepted: " + k.acceptedText() );
    };
    ConfigValue value;
    switch ( k.type )
    {
    case ConfigType::Float:
        if ( auto f = node.as_floating_point() )
            value = f->get();
        else if ( auto i = node.as_integer() )
            value = static_cast<double>( i->get() );
        else
            throw typeError();
        if ( !inRange( k, std::get<double>( value ) ) )
            throw InputError( at + ": key '" + k.name + "' = " + nodeText( node ) +
                              " is out of range; accepted: " + k.acceptedText() );
        break;
    case ConfigType::Integer:
        if ( auto i = node.as_integer() )
            value = i->get();
        else
            throw typeError();
        if ( !inRange( k, static_cast<double>( std::get<std::int64_t>( value ) ) ) )
            throw InputError( at + ": key '" + k.name + "' = " + nodeText( node ) +
                              " is out of range; accepted: " + k.acceptedText() );
        break;
    case ConfigType::Boolean:
        if ( auto b = node.as_boolean() )
            value = b->get();
        else
            throw typeError();
        break;
    case ConfigType::String:
        if ( auto s = node.as_string() )
            value = s->get();
        else
            throw typeError();
        if ( !k.choices.empty() &&
             std::find( k.choices.begin(), k.choices.end(), std::get<std::string>( value ) ) == k.choices.end() )
            throw InputError( at + ": key '" + k.name + "' = " + nodeText( node ) +
                              " is not accepted; accepted: " + k.acceptedText() );
        break;
    case ConfigType::FloatRows:
    {
        const toml::array* rows = node.as_array();
        if ( !rows )
            throw typeError();
        FloatRows table;
        for ( std::size_t r = 0; r < rows->size(); ++r )
        {
            const toml::array* row = ( *rows )[r].as_array();
            if ( !row || row->size() != k.row_width )
                throw InputError( at + ": key '" + k.name + "', row " + std::to_string( r + 1 ) + " must be " +
                                  std::to_string( k.row_width ) + " numbers, got " + nodeText( ( *rows )[r] ) +
                                  ( row ? " of " + std::to_string( row->size() ) : "" ) +
                                  "; accepted: " + k.acceptedText() );
            std::vector<double> numbers;
            for ( std::size_t c = 0; c < row->size(); ++c )
            {
                const toml::node& e = ( *row )[c];
                double v;
                if ( auto f = e.as_floating_point() )
                    v = f->get();
                else if ( auto i = e.as_integer() )
                    v = static_cast<double>( i->get() );
                else
                    throw InputError( at + ": key '" + k.name + "', row " + std::to_string( r + 1 ) + ", entry " +
                                      std::to_string( c + 1 ) + " must be a number, got " + nodeText( e ) +
                                      "; accepted: " + k.acceptedText() );
                if ( !inRange( k, v ) )
                    throw InputError( at + ": key '" + k.name + "', row " + std::to_string( r + 1 ) + ", entry " +
                                      std::to_string( c + 1 ) + " = " + nodeText( e ) +
                                      " is out of range; accepted: " + k.acceptedText() );
                numbers.push_back( v );
            }
            table.push_back( std::move( numbers ) );
        }
        value = std::move( table );
        break;
    }
    }
    return value;
}

void walk( const toml::table& table, const std::string& prefix, const std::string& source,
           std::map<std::string, ConfigValue>& values, std::map<std::string, bool>& given )
{
    for ( auto&& [key, node] : table )
    {
        const std::string name = prefix.empty() ? std::string( key.str() ) : prefix + "." + std::string( key.str() );
        const std::string at = where( source, node.source() );
        const ConfigKey* k = findKey( name );
        if ( !k && node.is_table() )
        {
            bool is_section = false;
            for ( const auto& s : configSchema() )
                is_section = is_section || s.name.rfind( name + ".", 0 ) == 0;
            if ( is_section )
            {
                walk( *node.as_table(), name, source, values, given );
                continue;
            }
        }
        if ( !k && node.is_table() )
        {
            std::string msg = at + ": unknown section [" + name + "]";
            std::string near;
            std::size_t best = 3; // suggest sections within edit distance 2
            for ( const auto& s : configSchema() )
            {
                const std::string section = s.name.substr( 0, s.name.rfind( '.' ) );
                const std::size_t d = editDistance( name, section );
                if ( d < best )
                {
                    best = d;
                    near = section;
                }
            }
            if ( !near.empty() )
                msg += "; did you mean [" + near + "]?";
            throw InputError( msg + " (`rubble config --list` shows every key)" );
        }
        if ( !k )
        {
            std::string msg = at + ": unknown key '" + name + "'";
            const std::string near = nearestConfigKey( name );
            if ( !near.empty() )
                msg += "; did you mean '" + near + "'?";
            msg += " (`rubble config --list` shows every key)";
            throw InputError( msg );
        }
        values[name] = convert( *k, node, at );
        given[name] = true;
    }
}
} // namespace

Config::Config()
{
    for ( const auto& k : configSchema() )
        _values[k.name] = k.default_value;
}

Config Config::fromString( const std::string& toml_text, const std::string& source_name )
{
    Config c;
    c._source = source_name;
    refuseTomlParserTraps( toml_text, source_name );
    toml::table table;
    try
    {
        table = toml::parse( toml_text, source_name );
    }
    catch ( const toml::parse_error& e )
    {
        std::ostringstream os;
        os << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
           << ": TOML syntax error: " << e.description();
        throw InputError( os.str() );
    }
    walk( table, "", source_name, c._values, c._given );
    return c;
}

namespace
{
constexpr std::uintmax_t kMaxConfigBytes = std::uintmax_t( 16 ) << 20;
}

Config Config::fromFile( const std::string& path )
{
    std::error_code ec;
    if ( std::filesystem::is_directory( path, ec ) )
        throw InputError( "configuration file '" + path +
                          "' is a directory (give a TOML file; `rubble config "
                          "--defaults` prints one with every key)" );
    if ( std::filesystem::exists( path, ec ) && !std::filesystem::is_regular_file( path, ec ) )
        throw InputError( "configuration file '" + path +
                          "' is not a regular file (a device or pipe); give a TOML file" );
    if ( std::filesystem::is_regular_file( path, ec ) && std::filesystem::file_size( path, ec ) > kMaxConfigBytes )
        throw InputError( "configuration file '" + path + "' is larger than " +
                          std::to_string( kMaxConfigBytes >> 20 ) + " MiB: not a configuration" );
    std::ifstream in( path );
    if ( !in )
        throw InputError( "cannot open configuration file '" + path +
                          "': no such file or not readable (give a TOML file; `rubble config --defaults` "
                          "prints one with every key)" );
    std::stringstream buffer;
    buffer << in.rdbuf();
    return fromString( buffer.str(), path );
}

void Config::set( const std::string& assignment )
{
    const auto eq = assignment.find( '=' );
    if ( eq == std::string::npos )
        throw InputError( "command-line override '" + assignment + "' must look like section.key=value" );
    const std::string key = assignment.substr( 0, eq );
    std::string value = assignment.substr( eq + 1 );
    const ConfigKey* k = findKey( key );
    if ( k && k->type == ConfigType::String && ( value.empty() || ( value.front() != '"' && value.front() != '\'' ) ) )
        value = formatConfigValue( ConfigValue( value ) );
    // Reuse the file path: "a.b=v" is valid TOML with a dotted key.
    Config parsed = fromString( key + " = " + value, "command line '" + assignment + "'" );
    for ( auto& [name, g] : parsed._given )
    {
        _values[name] = parsed._values[name];
        _given[name] = g;
    }
}

const ConfigValue& Config::lookup( const std::string& key, ConfigType expected ) const
{
    const ConfigKey* k = findKey( key );
    if ( !k || k->type != expected )
        throw std::logic_error( "rubble internal error: configuration key '" + key +
                                "' is not in the schema with the requested type" );
    return _values.at( key );
}

const ConfigValue& Config::value( const std::string& key ) const
{
    const ConfigKey* k = findKey( key );
    if ( !k )
        throw std::logic_error( "rubble internal error: configuration key '" + key + "' is not in the schema" );
    return _values.at( key );
}

double Config::getFloat( const std::string& key ) const { return std::get<double>( lookup( key, ConfigType::Float ) ); }
std::int64_t Config::getInt( const std::string& key ) const
{
    return std::get<std::int64_t>( lookup( key, ConfigType::Integer ) );
}
bool Config::getBool( const std::string& key ) const { return std::get<bool>( lookup( key, ConfigType::Boolean ) ); }
const std::string& Config::getString( const std::string& key ) const
{
    return std::get<std::string>( lookup( key, ConfigType::String ) );
}
const FloatRows& Config::getFloatRows( const std::string& key ) const
{
    return std::get<FloatRows>( lookup( key, ConfigType::FloatRows ) );
}
bool Config::isSet( const std::string& key ) const { return _given.count( key ) > 0; }

std::string Config::resolvedToml() const
{
    std::ostringstream os;
    os << "# rubble resolved configuration (source: " << _source << ")\n";
    std::string section;
    for ( const auto& k : configSchema() )
    {
        const auto dot = k.name.find( '.' );
        const std::string s = k.name.substr( 0, dot );
        if ( s != section )
        {
            os << ( section.empty() ? "" : "\n" ) << "[" << s << "]\n";
            section = s;
        }
        os << k.name.substr( dot + 1 ) << " = " << formatConfigValue( _values.at( k.name ) ) << "\n";
    }
    return os.str();
}

} // namespace rubble
