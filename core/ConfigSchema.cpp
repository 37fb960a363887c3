// The schema: the keys rubble accepts, composed by the application from each floor's sections
// (installRubbleConfigSchema, core/app/pile/RubbleConfigSchema.cpp) and installed once at start;
// and the builders of its entries (ConfigKeys.hpp). docs/config.md is generated from it
// (`rubble config --markdown`; a test keeps it in sync).
#include "ConfigKeys.hpp"

#include <set>
#include <stdexcept>

namespace rubble
{
namespace
{
std::vector<ConfigKey>& installedSchema()
{
    static std::vector<ConfigKey> schema;
    return schema;
}
} // namespace

namespace config_keys
{
ConfigKey floatKey( std::string name, double def, std::string unit, std::string doc, double lo, double hi,
                    bool lo_exclusive )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::Float;
    k.default_value = def;
    k.unit = std::move( unit );
    k.doc = std::move( doc );
    k.min = lo;
    k.max = hi;
    k.min_exclusive = lo_exclusive;
    return k;
}
ConfigKey intKey( std::string name, std::int64_t def, std::string doc, double lo, double hi )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::Integer;
    k.default_value = def;
    k.doc = std::move( doc );
    k.min = lo;
    k.max = hi;
    return k;
}
ConfigKey boolKey( std::string name, bool def, std::string doc )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::Boolean;
    k.default_value = def;
    k.doc = std::move( doc );
    return k;
}
ConfigKey stringKey( std::string name, std::string def, std::string doc, std::vector<std::string> choices )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::String;
    k.default_value = std::move( def );
    k.doc = std::move( doc );
    k.choices = std::move( choices );
    return k;
}
ConfigKey rowsKey( std::string name, std::size_t width, std::string unit, std::string doc, double lo, double hi )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::FloatRows;
    k.default_value = FloatRows{};
    k.row_width = width;
    k.unit = std::move( unit );
    k.doc = std::move( doc );
    k.min = lo;
    k.max = hi;
    return k;
}
} // namespace config_keys

void setConfigSchema( std::vector<ConfigKey> keys )
{
    std::set<std::string> names;
    for ( const auto& k : keys )
        if ( !names.insert( k.name ).second )
            throw std::logic_error( "configuration schema: key '" + k.name + "' is declared twice" );
    installedSchema() = std::move( keys );
}

const std::vector<ConfigKey>& configSchema()
{
    const auto& schema = installedSchema();
    if ( schema.empty() )
        throw std::logic_error( "no configuration schema installed: call installRubbleConfigSchema() "
                                "(core/app/pile/RubbleConfigSchema.hpp) before making a Config" );
    return schema;
}
} // namespace rubble
