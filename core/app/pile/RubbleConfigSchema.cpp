#include "RubbleConfigSchema.hpp"

#include "BuildKeys.hpp"

#include "core/app/run/RunConfigSections.hpp"

namespace rubble
{
void installRubbleConfigSchema()
{
    std::vector<ConfigKey> all;
    for ( auto section : { runConfigKeys, initialConfigKeys, gravityConfigKeys, contactConfigKeys, wallsConfigKeys,
                           spinConfigKeys, analysisConfigKeys, buildConfigKeys, outputConfigKeys, safetyConfigKeys } )
        for ( auto& k : section() )
            all.push_back( std::move( k ) );
    setConfigSchema( std::move( all ) );
}
} // namespace rubble
