#pragma once
// The configuration sections of the run floor, each declared beside the code that reads it (the
// *Keys.cpp files of this folder); installRubbleConfigSchema (core/app/pile) composes them with the
// builder's into rubble's schema, in the order of docs/config.md.
#include "core/Config.hpp"

#include <vector>

namespace rubble
{
std::vector<ConfigKey> runConfigKeys();      // [run]       RunKeys.cpp: the time loop
std::vector<ConfigKey> initialConfigKeys();  // [initial]   InitialKeys.cpp: the initial state
std::vector<ConfigKey> gravityConfigKeys();  // [gravity]   ForceFieldKeys.cpp: self-gravity
std::vector<ConfigKey> contactConfigKeys();  // [contact]   ForceFieldKeys.cpp: the contact law
std::vector<ConfigKey> wallsConfigKeys();    // [walls]     ForceFieldKeys.cpp: plane walls, the shaker
std::vector<ConfigKey> spinConfigKeys();     // [spin]      SpinKeys.cpp: the spin-up path and controller
std::vector<ConfigKey> analysisConfigKeys(); // [analysis]  AnalysisKeys.cpp: eta_B, stresses
std::vector<ConfigKey> outputConfigKeys();   // [output]    RunKeys.cpp: files and progress
std::vector<ConfigKey> safetyConfigKeys();   // [safety]    RunKeys.cpp: health checks
} // namespace rubble
