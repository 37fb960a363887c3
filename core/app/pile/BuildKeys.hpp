#pragma once
// The [build] section of the configuration (BuildKeys.cpp), beside the builder that reads it.
#include "core/Config.hpp"

#include <vector>

namespace rubble
{
std::vector<ConfigKey> buildConfigKeys();
} // namespace rubble
