#pragma once
// Building schema entries: each floor declares the keys it reads beside the code that reads them
// (e.g. core/app/run/SpinKeys.cpp), with unit, default, accepted range and documentation; the
// application composes them into the schema (installRubbleConfigSchema) that Config checks files
// against and docs/config.md is generated from.
#include "Config.hpp"

#include <limits>
#include <string>
#include <vector>

namespace rubble::config_keys
{
inline constexpr double inf = std::numeric_limits<double>::infinity();

// A number in [lo, hi] (lo excluded when lo_exclusive), in `unit`.
ConfigKey floatKey( std::string name, double def, std::string unit, std::string doc, double lo, double hi,
                    bool lo_exclusive = false );
ConfigKey intKey( std::string name, std::int64_t def, std::string doc, double lo, double hi );
ConfigKey boolKey( std::string name, bool def, std::string doc );
// choices: the accepted values (empty: any string).
ConfigKey stringKey( std::string name, std::string def, std::string doc, std::vector<std::string> choices = {} );
// An array of rows of `width` numbers, each in [lo, hi].
ConfigKey rowsKey( std::string name, std::size_t width, std::string unit, std::string doc, double lo, double hi );
} // namespace rubble::config_keys
