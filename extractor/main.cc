// vpr-extractor: images in (folders, video, cameras, ROS 2 image topics), Region-VLAD descriptors out
// on DDS for vpr-matcher. Flags bind to ExtractorOptions (extractor_flags.h). Exit code 0 on
// success, 1 on error, 2 on bad usage.
#include <atomic>
#include <csignal>
#include <exception>

#include "extractor/extractor_flags.h"
#include "extractor/extractor_service.h"
#include "util/command_line.h"
#include "util/log.h"

namespace {

std::atomic<bool> g_interrupted{false};
void OnSignal(int) { g_interrupted = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Encodes every image of its inputs and publishes the descriptors for vpr-matcher: enrolments "
      "(--role reference) on rt/vpr/enrolments, queries (--role query) on rt/vpr/queries (docs/dds.md, \"Topics\").",
      "vpr-extractor"};
  vpr::SetUpCommandLine(app);
  vpr::extractor::ExtractorOptions options;
  vpr::extractor::AddExtractorFlags(app, &options);
  if (const std::optional<int> exit = vpr::ParseCommandLine(app, argc, argv)) return *exit;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  int code = vpr::kExitError;
  try {
    vpr::extractor::ExtractorService service(std::move(options));
    vpr::ProcessLog().SetId(service.client_id());
    code = service.run(&g_interrupted);
  } catch (const std::exception& e) {
    vpr::LogError(e.what());
  }
  vpr::ProcessLog().FlushRepeats(true);
  return code;
}
