// `rubble config`: the configuration keys (list, defaults as TOML, the Markdown reference) and
// checking a file.
#include "Subcommand.hpp"

#include "core/Config.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace rubble
{
namespace
{
struct ConfigCommandOptions
{
    bool list = false, defaults = false, markdown = false;
    std::string check_file;
};

int configCommand( const ConfigCommandOptions& o )
{
    if ( !o.check_file.empty() )
    {
        std::cout << Config::fromFile( o.check_file ).resolvedToml();
        return 0;
    }
    if ( o.markdown )
        std::cout << Config::markdownReference();
    else if ( o.defaults )
        std::cout << Config::defaultsToml();
    else
        for ( const auto& k : configSchema() )
            std::cout << k.name << " = " << formatConfigValue( k.default_value ) << "    # " << k.acceptedText()
                      << "\n";
    return 0;
}
} // namespace

Subcommand addConfigCommand( CLI::App& app )
{
    auto o = std::make_shared<ConfigCommandOptions>();
    auto* config = app.add_subcommand( "config", "Configuration keys: list, defaults, check a file" );
    config->add_flag( "--list", o->list, "One line per key: name, default, accepted values" );
    config->add_flag( "--defaults", o->defaults, "A TOML file with every key, its default and documentation" );
    config->add_flag( "--markdown", o->markdown, "The key reference as Markdown (docs/config.md)" );
    config->add_option( "--check", o->check_file, "Validate a configuration file and print it resolved" );
    return { config, false, [o] { return configCommand( *o ); } };
}
} // namespace rubble
