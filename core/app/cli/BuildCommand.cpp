// `rubble build CONFIG`: a rubble-pile model from a shape model (docs/builder.md).
#include "Subcommand.hpp"

#include "core/Config.hpp"
#include "core/app/pile/PileBuilder.hpp"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace rubble
{
namespace
{
struct BuildCommandOptions
{
    std::string config;
    std::vector<std::string> overrides;
    bool quiet = false;
};

int buildCommand( const BuildCommandOptions& o )
{
    Config c = Config::fromFile( o.config );
    for ( const auto& s : o.overrides )
        c.set( s );
    const auto r = buildPile( c, o.quiet );
    std::cout << PileSummary::markdownHeader() << r.summary.markdownRow() << "built in " << r.wall_s
              << " s wall\n  pile    " << r.output << "   (runs start from it: initial.kind = \"file\")\n"
              << "  report  " << r.report << "\n";
    return 0;
}
} // namespace

Subcommand addBuildCommand( CLI::App& app )
{
    auto o = std::make_shared<BuildCommandOptions>();
    auto* build =
        app.add_subcommand( "build", "Build a rubble-pile model from a shape model (Table 2 configurations)" );
    build->add_option( "config", o->config, "Builder configuration (TOML, [build] keys; see configs/build-*.toml)" )
        ->required();
    build->add_option( "--set", o->overrides, "Override a key: section.key=value (repeatable)" );
    build->add_flag( "--quiet,-q", o->quiet, "No progress lines" );
    return { build, true, [o] { return buildCommand( *o ); } };
}
} // namespace rubble
