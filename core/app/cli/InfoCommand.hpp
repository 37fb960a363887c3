#pragma once
#include <ostream>
#include <string>

namespace rubble
{
// `rubble info FILE`: what a snapshot, checkpoint or diagnostics file holds.
void printFileInfo( const std::string& path, std::ostream& os, bool show_config );
} // namespace rubble
