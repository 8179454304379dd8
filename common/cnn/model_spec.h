// A model spec: the small text file that says how to load a CNN and turn an image into its input
// (format in docs/model_specs.md). Specs shipped with the project live in deploy/models/.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace vpr {

enum class ResizeMode {
  kPlain,       // resize the whole image to input size (the paper's code)
  kCenterCrop,  // short side to the input size, then centre crop
};

struct ModelSpec {
  std::string name;                // id recorded in vocabularies, e.g. "squeezenet1.1_places365"
  std::string description;         // one line for `vpr models`
  std::string format;              // "caffe" or "onnx"
  std::string dir;                 // folder of the files below (${VAR} expanded)
  std::string weights;             // .caffemodel or .onnx, relative to dir
  std::string config;              // .prototxt for caffe; empty for onnx
  int input_width = 227;
  int input_height = 227;
  ResizeMode resize = ResizeMode::kPlain;
  std::string interpolation = "linear";  // "linear" or "area" (cv::resize)
  std::vector<double> mean = {0, 0, 0};  // subtracted per input channel, in network channel order
  double scale = 1.0;                    // multiplies (pixel - mean)
  bool swap_rb = false;                  // true when the network takes RGB (images load as BGR)
  std::string default_blob;              // feature blob used unless another is asked for
  std::vector<std::string> blobs;        // blobs known to give K x H x W maps (documentation, `vpr models`)
  std::string layer_prefix;              // prepended to a blob to get OpenCV's layer name (ONNX: "onnx_node!")
  std::map<std::string, std::string> layer_for_blob;  // explicit blob -> OpenCV layer (in-place ReLU)
  std::vector<std::string> nonnegative_blobs;         // blobs checked for min >= 0 after each forward
  std::string source_file;                            // where the spec was read from

  std::string WeightsPath() const;
  std::string ConfigPath() const;
  // OpenCV layer whose output is `blob`.
  std::string LayerFor(const std::string& blob) const;
  bool IsNonnegative(const std::string& blob) const;
};

// Parses a spec file; throws naming the file and line for an unknown key or bad value.
ModelSpec ReadModelSpec(const std::string& path);
ModelSpec ParseModelSpec(const std::string& text, const std::string& source);

// Folder of shipped specs: $VPR_MODEL_SPECS if set, else share/vpr/models of the install prefix (or
// of the build tree: deploy/models), util/data_dir.h.
std::string ModelSpecDir();
// A spec by name (looked up in ModelSpecDir as NAME.model) or by path (anything containing '/' or
// ending in .model). Throws listing the known names when not found.
ModelSpec FindModelSpec(const std::string& name_or_path);
// All specs in ModelSpecDir, sorted by name.
std::vector<ModelSpec> ListModelSpecs();

// $VPR_SHARED_DIR or "../shared".
std::string SharedDir();

}  // namespace vpr
