#include "StudyFile.hpp"

#include "Tc3Checks.hpp"

#include "core/Error.hpp"
#include "core/app/run/SpinParams.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{
const std::set<std::string> kStudyKeys = {
    "name",          "base",         "dir",          "order",       "parallel_jobs",    "threads_per_job",
    "ranks_per_job", "set",          "search_tc3",   "hold_s",      "search_min_h",     "search_max_h",
    "search_step_h", "fit_period_h", "batch_header", "convergence", "creep_eta_events", "creep_lift_off" };
const std::set<std::string> kStudyStringKeys = { "name", "base", "dir", "order" };
const std::set<std::string> kCaseKeys = { "name", "configuration", "label", "build_file", "set" };
const std::set<std::string> kConfigurationKeys = { "build_file", "set" };

std::string listOf( const std::set<std::string>& keys )
{
    std::string s;
    for ( const auto& k : keys )
        s += ( s.empty() ? "" : ", " ) + k;
    return s;
}

std::string where( const std::string& source, const toml::node& n )
{
    // A value from `rubble study --set study.key=value` has no line in the file.
    if ( n.source().begin.line == 0 )
        return source + " with --set study.<key>";
    std::ostringstream os;
    os << source << ":" << n.source().begin.line;
    return os.str();
}

class Reader
{
  public:
    Reader( const toml::table& t, std::string source, std::string section )
        : _t( t ), _source( std::move( source ) ), _section( std::move( section ) )
    {
    }

    void checkKeys( const std::set<std::string>& known ) const
    {
        for ( const auto& [k, v] : _t )
            if ( !known.count( std::string( k.str() ) ) )
                throw InputError( where( _source, v ) + ": unknown key '" + std::string( k.str() ) + "' in " +
                                  _section + "; accepted: " + listOf( known ) );
    }

    std::string str( const char* key, const std::string& fallback, bool required = false ) const
    {
        const toml::node* n = _t.get( key );
        if ( !n )
        {
            if ( required )
                throw InputError( _source + ": " + _section + " needs '" + key + "'" );
            return fallback;
        }
        if ( !n->is_string() )
            throw InputError( where( _source, *n ) + ": " + _section + "." + key + " must be a string" );
        return n->as_string()->get();
    }

    double num( const char* key, double fallback, double min, bool exclusive ) const
    {
        const toml::node* n = _t.get( key );
        if ( !n )
            return fallback;
        double v = 0;
        if ( n->is_floating_point() )
            v = n->as_floating_point()->get();
        else if ( n->is_integer() )
            v = double( n->as_integer()->get() );
        else
            throw InputError( where( _source, *n ) + ": " + _section + "." + key + " must be a number" );
        if ( exclusive ? !( v > min ) : !( v >= min ) )
            throw InputError( where( _source, *n ) + ": " + _section + "." + key + " = " + std::to_string( v ) +
                              "; accepted: " + ( exclusive ? "> " : ">= " ) + std::to_string( min ) );
        return v;
    }

    int integer( const char* key, int fallback, int min ) const
    {
        const toml::node* n = _t.get( key );
        if ( !n )
            return fallback;
        if ( !n->is_integer() || n->as_integer()->get() < min )
            throw InputError( where( _source, *n ) + ": " + _section + "." + key +
                              " must be an integer >= " + std::to_string( min ) );
        return int( n->as_integer()->get() );
    }

    bool boolean( const char* key, bool fallback ) const
    {
        const toml::node* n = _t.get( key );
        if ( !n )
            return fallback;
        if ( !n->is_boolean() )
            throw InputError( where( _source, *n ) + ": " + _section + "." + key + " must be true or false" );
        return n->as_boolean()->get();
    }

    std::vector<std::string> strings( const char* key ) const
    {
        std::vector<std::string> out;
        const toml::node* n = _t.get( key );
        if ( !n )
            return out;
        const toml::array* a = n->as_array();
        if ( !a )
            throw InputError( where( _source, *n ) + ": " + _section + "." + key +
                              " must be an array of strings, e.g. [\"spin.period_final_h=2.2\"]" );
        for ( const auto& e : *a )
        {
            if ( !e.is_string() )
                throw InputError( where( _source, e ) + ": " + _section + "." + key + " must hold strings only" );
            out.push_back( e.as_string()->get() );
        }
        return out;
    }

  private:
    const toml::table& _t;
    std::string _source, _section;
};

// The [build] keys a builder file sets (not build.output and build.work_dir, which the study sets),
// as "build.key=value" assignments.
std::vector<std::string> buildAssignments( const Config& b )
{
    std::vector<std::string> out;
    for ( const auto& k : configSchema() )
    {
        if ( k.name.rfind( "build.", 0 ) != 0 || k.name == "build.output" || k.name == "build.work_dir" ||
             !b.isSet( k.name ) )
            continue;
        out.push_back( k.name + "=" + formatConfigValue( b.value( k.name ) ) );
    }
    return out;
}

// A build_file value resolved against the study file's folder ("" stays ""); `who` leads the message.
std::string buildFilePath( const std::string& value, const std::string& base_dir, const std::string& who )
{
    if ( value.empty() )
        return value;
    const std::string path =
        fs::path( value ).is_absolute() ? value : ( fs::path( base_dir ) / value ).lexically_normal().string();
    if ( !fs::exists( path ) )
        throw InputError( who + ": build_file = '" + value + "' (looked for '" + path +
                          "'): no such file; a relative path is read from the study file's folder" );
    return path;
}

struct ConfigurationDefaults
{
    std::string build_file;        // resolved, or ""
    std::vector<std::string> sets; // applied before the case's own
};

bool safeName( const std::string& s )
{
    if ( s.empty() || s == "." || s == ".." || s == "piles" )
        return false;
    for ( char c : s )
        if ( !( std::isalnum( static_cast<unsigned char>( c ) ) || c == '-' || c == '_' || c == '.' ) )
            return false;
    return true;
}

// A word TOML would not read as a value (no quotes, not a number, boolean, array or table).
bool isBareWord( const std::string& v )
{
    if ( v.empty() || v == "true" || v == "false" || v == "inf" || v == "nan" ||
         !std::isalpha( static_cast<unsigned char>( v.front() ) ) )
        return false;
    for ( const char c : v )
        if ( !std::isalnum( static_cast<unsigned char>( c ) ) && c != '_' && c != '-' && c != '.' && c != '/' )
            return false;
    return true;
}
} // namespace

bool isStudyKeySet( const std::string& a ) { return a.rfind( "study.", 0 ) == 0; }

StudySpec parseStudy( const std::string& text, const std::string& source, const std::string& base_dir,
                      const StudyOverrides& command_line )
{
    toml::table root;
    try
    {
        root = toml::parse( text, source );
    }
    catch ( const toml::parse_error& e )
    {
        std::ostringstream os;
        os << source << ":" << e.source().begin.line << ": " << e.description();
        throw InputError( os.str() );
    }
    // "study.key=value" from the command line replaces the [study] table's key (checked below as if
    // the file had it).
    for ( const auto& a : command_line.sets )
    {
        if ( !isStudyKeySet( a ) )
            continue;
        const auto eq = a.find( '=' );
        if ( eq == std::string::npos || eq <= 6 )
            throw InputError( "--set \"" + a + "\": expected study.key=value" );
        toml::table one;
        try
        {
            // A bare word for a string key (study.order=rows) is a string, as in a run's --set;
            // anything else is TOML.
            const std::string key = a.substr( 6, eq - 6 ), value = a.substr( eq + 1 );
            const bool quote = kStudyStringKeys.count( key ) && isBareWord( value );
            const std::string line = key + " = " + ( quote ? "\"" + value + "\"" : value );
            one = toml::parse( std::string_view( line ), std::string_view( "--set" ) );
        }
        catch ( const toml::parse_error& e )
        {
            throw InputError( "--set \"" + a + "\": " + std::string( e.description() ) +
                              " (strings need quotes: study.name='\"x\"')" );
        }
        if ( !root["study"].as_table() )
            root.insert( "study", toml::table{} );
        for ( auto&& [k, v] : one )
            root["study"].as_table()->insert_or_assign( k, v );
    }
    for ( const auto& [k, v] : root )
        if ( k.str() != "study" && k.str() != "case" && k.str() != "configuration" )
            throw InputError( where( source, v ) + ": unknown table '" + std::string( k.str() ) +
                              "'; a study file has [study], [configuration.<name>] and [[case]] tables" );
    const toml::table* st = root["study"].as_table();
    if ( !st )
        throw InputError( source + ": needs a [study] table (keys: " + listOf( kStudyKeys ) + ")" );
    Reader r( *st, source, "[study]" );
    r.checkKeys( kStudyKeys );
    StudySpec s;
    s.source = source;
    s.command_line = command_line;
    s.name = r.str( "name", fs::path( source ).stem().string() );
    if ( !safeName( s.name ) )
        throw InputError( source + ": [study] name = '" + s.name + "'; accepted: letters, digits, '-', '_', '.'" );
    s.dir = command_line.dir.empty() ? r.str( "dir", "output/studies/" + s.name ) : command_line.dir;
    const std::string base = r.str( "base", "", true );
    s.base_config = fs::path( base ).is_absolute() ? base : ( fs::path( base_dir ) / base ).lexically_normal().string();
    if ( !fs::exists( s.base_config ) )
        throw InputError( source + ": [study] base = '" + base + "' (looked for '" + s.base_config +
                          "'): no such file; a relative path is read from the study file's folder" );
    s.base = Config::fromFile( s.base_config );
    s.parallel_jobs = r.integer( "parallel_jobs", 1, 1 );
    s.threads_per_job = r.integer( "threads_per_job", 1, 1 );
    s.ranks_per_job = r.integer( "ranks_per_job", 1, 1 );
    s.sets = r.strings( "set" );
    s.search_tc3 = r.boolean( "search_tc3", true );
    s.hold_s = r.num( "hold_s", s.hold_s, 0.0, true );
    s.search_min_h = r.num( "search_min_h", 0.0, 0.0, false );
    s.search_max_h = r.num( "search_max_h", 0.0, 0.0, false );
    s.search_step_h = r.num( "search_step_h", 0.01, 0.0, true );
    s.fit_period_h = r.num( "fit_period_h", 2.26, 0.0, true );
    s.creep_eta_events = r.boolean( "creep_eta_events", false );
    s.creep_lift_off = r.boolean( "creep_lift_off", false );
    s.batch_header = r.strings( "batch_header" );
    const std::string order = r.str( "order", "makespan" );
    if ( order != "makespan" && order != "rows" )
        throw InputError( source + ": [study] order = '" + order +
                          "'; accepted: \"makespan\" (spin-ups before holds: the shortest study) or \"rows\" "
                          "(a spun-up case's holds before another case's spin-up: finished rows first)" );
    s.rows_first = order == "rows";
    s.convergence = r.strings( "convergence" );
    for ( const auto& v : s.convergence )
    {
        const auto& ok = tc3CheckVariants();
        if ( std::find( ok.begin(), ok.end(), v ) == ok.end() )
            throw InputError( source + ": [study] convergence = [..., \"" + v +
                              "\", ...]: unknown check; accepted: " + tc3CheckAccepted() );
        if ( std::count( s.convergence.begin(), s.convergence.end(), v ) > 1 )
            throw InputError( source + ": [study] convergence names \"" + v + "\" twice" );
    }
    if ( s.search_max_h > 0 && s.search_max_h <= s.search_min_h )
        throw InputError( source + ": [study] search_max_h = " + std::to_string( s.search_max_h ) +
                          " must exceed search_min_h = " + std::to_string( s.search_min_h ) );

    // [configuration.<name>]: build_file and set shared by every case of that configuration.
    std::map<std::string, ConfigurationDefaults> defaults;
    if ( const toml::node* conf = root.get( "configuration" ) )
    {
        const toml::table* ct = conf->as_table();
        if ( !ct )
            throw InputError( where( source, *conf ) +
                              ": 'configuration' must be tables [configuration.<name>] (keys: " +
                              listOf( kConfigurationKeys ) + ")" );
        for ( const auto& [k, v] : *ct )
        {
            const std::string name( k.str() );
            const std::string section = "[configuration." + name + "]";
            const toml::table* t = v.as_table();
            if ( !t )
                throw InputError( where( source, v ) + ": " + section +
                                  " must be a table (keys: " + listOf( kConfigurationKeys ) + ")" );
            Reader dr( *t, source, section );
            dr.checkKeys( kConfigurationKeys );
            ConfigurationDefaults d;
            d.build_file = buildFilePath( dr.str( "build_file", "" ), base_dir, where( source, v ) + ": " + section );
            d.sets = dr.strings( "set" );
            defaults.emplace( name, std::move( d ) );
        }
    }

    const toml::array* cases = root["case"].as_array();
    if ( !cases || cases->empty() )
        throw InputError( source + ": needs at least one [[case]] (keys: " + listOf( kCaseKeys ) + ")" );
    std::set<std::string> names;
    for ( const auto& node : *cases )
    {
        const toml::table* ct = node.as_table();
        if ( !ct )
            throw InputError( where( source, node ) + ": [[case]] entries must be tables" );
        const std::string section = "[[case]] " + std::to_string( s.cases.size() + 1 );
        Reader cr( *ct, source, section );
        cr.checkKeys( kCaseKeys );
        StudyCase c;
        c.name = cr.str( "name", "", true );
        if ( !safeName( c.name ) )
            throw InputError( where( source, node ) + ": " + section + " name = '" + c.name +
                              "'; accepted: letters, digits, '-', '_', '.' (it names a folder; not 'piles')" );
        if ( !names.insert( c.name ).second )
            throw InputError( where( source, node ) + ": case name '" + c.name + "' is used twice" );
        c.configuration = cr.str( "configuration", c.name );
        c.label = cr.str( "label", "" );
        c.sets = cr.strings( "set" );
        c.build_file =
            buildFilePath( cr.str( "build_file", "" ), base_dir, where( source, node ) + ": case '" + c.name + "'" );
        // The configuration's defaults: its build_file when the case names none, its sets before the case's.
        if ( const auto d = defaults.find( c.configuration ); d != defaults.end() )
        {
            if ( c.build_file.empty() )
                c.build_file = d->second.build_file;
            c.sets.insert( c.sets.begin(), d->second.sets.begin(), d->second.sets.end() );
            c.configuration_sets = d->second.sets.size();
        }
        if ( !c.build_file.empty() )
            c.build_sets = buildAssignments( Config::fromFile( c.build_file ) );
        s.cases.push_back( std::move( c ) );
    }
    for ( const auto& [name, d] : defaults )
        if ( std::none_of( s.cases.begin(), s.cases.end(),
                           [&n = name]( const StudyCase& c ) { return c.configuration == n; } ) )
            throw InputError( source + ": [configuration." + name + "] matches no case (a case's configuration = \"" +
                              name + "\", or its name when it has none)" );
    // Every case's configuration must be valid now, not hours into the study.
    for ( const auto& c : s.cases )
        caseConfig( s, c );
    return s;
}

StudySpec readStudyFile( const std::string& path, const StudyOverrides& command_line )
{
    std::ifstream in( path );
    if ( !in )
        throw InputError( "study file '" + path + "' cannot be opened" );
    std::stringstream ss;
    ss << in.rdbuf();
    return parseStudy( ss.str(), path, fs::path( path ).parent_path().string(), command_line );
}

Config caseConfig( const StudySpec& spec, const StudyCase& c )
{
    Config cfg = spec.base;
    // lead: who set it, for the message ("s.toml: case 'a' set", "--set").
    auto apply = [&]( const std::string& a, const std::string& lead )
    {
        try
        {
            cfg.set( a );
        }
        catch ( const InputError& e )
        {
            throw InputError( lead + " \"" + a + "\": " + e.what() );
        }
    };
    for ( const auto& a : spec.sets )
        apply( a, spec.source + ": [study] set" );
    for ( const auto& a : c.build_sets )
        apply( a, spec.source + ": case '" + c.name + "' (build_file " + c.build_file + ") set" );
    for ( std::size_t i = 0; i < c.sets.size(); ++i )
        apply( c.sets[i], spec.source + ( i < c.configuration_sets
                                              ? ": [configuration." + c.configuration + "] set (case '" + c.name + "')"
                                              : ": case '" + c.name + "' set" ) );
    for ( const auto& a : spec.command_line.sets )
        if ( !isStudyKeySet( a ) )
            apply( a, "--set" );
    if ( !SpinParams::fromConfig( cfg ).enabled )
        throw InputError( spec.source + ": case '" + c.name +
                          "': spin.enabled is false in its configuration; a study "
                          "runs spin-ups (set spin.enabled = true in " +
                          spec.base_config + ")" );
    return cfg;
}
} // namespace rubble
