// The DDS flags of every executable that creates participants (vpr-matcher, vpr-extractor, vpr's
// DDS commands, the benchmarks), bound once here: --domain (0..232, checked while parsing; default
// $ROS_DOMAIN_ID as for ROS 2 nodes, else 0), --namespace NS (every vpr topic under ROS 2 namespace
// NS, dds/topics.h; checked while parsing), --dds-profiles FILE, --dds-profile NAME, --security DIR
// (a folder or 'none', checked while parsing; its files when the participant is made), in the help's
// "DDS" group. A new participant setting is a field of DdsOptions plus one option here, so that every
// executable takes it alike.
#pragma once

#include <CLI/CLI.hpp>

#include "dds/participant.h"

namespace vpr::dds {

// The environment variable --domain defaults to (ROS 2's).
constexpr const char* kDomainIdVariable = "ROS_DOMAIN_ID";

void AddDdsFlags(CLI::App& app, DdsOptions* options);

}  // namespace vpr::dds
