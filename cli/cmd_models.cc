#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "cnn/feature_network.h"
#include "cnn/model_spec.h"
#include "util/command_line.h"

namespace vpr::cli {

namespace {

// Every layer of the model with its output shape at the spec's input size: for choosing a blob.
int PrintLayers(const std::string& model) {
  const ModelSpec spec = FindModelSpec(model);
  FeatureNetwork net(spec);
  const std::vector<cv::dnn::MatShape> input = {{1, 3, spec.input_height, spec.input_width}};
  std::vector<int> ids;
  std::vector<std::vector<cv::dnn::MatShape>> in_shapes, out_shapes;
  net.net().getLayersShapes(input, ids, in_shapes, out_shapes);
  const std::vector<std::string> names = net.net().getLayerNames();
  std::printf("%s at %dx%d (OpenCV layer names; a spec's blob maps to a layer by layer_prefix / layer.<blob>)\n",
              spec.name.c_str(), spec.input_width, spec.input_height);
  for (size_t i = 0; i < ids.size(); ++i) {
    const int id = ids[i];
    if (id <= 0 || id > static_cast<int>(names.size()) || out_shapes[i].empty()) continue;
    std::string shape;
    for (size_t d = 0; d < out_shapes[i][0].size(); ++d) shape += (d ? "x" : "") + std::to_string(out_shapes[i][0][d]);
    std::printf("  %-60s %s\n", names[id - 1].c_str(), shape.c_str());
  }
  return 0;
}

int ListModels() {
  for (const ModelSpec& s : ListModelSpecs()) {
    const bool present =
        std::filesystem::exists(s.WeightsPath()) && (s.config.empty() || std::filesystem::exists(s.ConfigPath()));
    std::printf("%-28s %-5s %dx%d %-11s blob %-14s %s\n", s.name.c_str(), s.format.c_str(), s.input_width,
                s.input_height, s.resize == ResizeMode::kPlain ? "plain" : "center-crop", s.default_blob.c_str(),
                present ? "[files present]" : "[files missing]");
    if (!s.description.empty()) std::printf("    %s\n", s.description.c_str());
    std::string blobs;
    for (const auto& b : s.blobs) blobs += " " + b;
    std::printf("    blobs:%s\n    files: %s\n", blobs.c_str(), s.WeightsPath().c_str());
  }
  return 0;
}

}  // namespace

void AddModelsCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app = AddCommand(vpr, "models", "list the model specs and whether their files are present");
  Explain(app, "The specs are read from " + ModelSpecDir() +
                   " (VPR_MODEL_SPECS). --layers NAME loads a model and prints every layer with its output shape.");
  auto layers = std::make_shared<std::string>();
  app->add_option("--layers", *layers, "load this model and print every layer with its output shape")
      ->type_name("NAME|PATH");
  commands.push_back({app, [layers] { return layers->empty() ? ListModels() : PrintLayers(*layers); }});
}

}  // namespace vpr::cli
