// The DDS flags of every executable that creates participants (vpr-matcher, vpr-extractor, vpr's
// DDS commands, the benchmarks), bound once here: --domain (0..232, checked while parsing),
// --dds-profiles FILE, --dds-profile NAME, --security DIR (a folder or 'none', checked while parsing;
// its files when the participant is made), in the help's "DDS" group. A new participant setting
// (--namespace NS) is a field of DdsOptions plus one line here, so that every executable takes it alike.
#pragma once

#include <CLI/CLI.hpp>

#include "dds/participant.h"

namespace vpr::dds {

void AddDdsFlags(CLI::App& app, DdsOptions* options);

}  // namespace vpr::dds
