// Model specs (common/cnn/model_spec.h): parsing, errors naming file:line, variable expansion, lookup,
// and the specs shipped in deploy/models.
#include "cnn/model_spec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::ScopedEnv;
using testing::TempDir;

const char* kGood =
    "# a comment line\n"
    "name = tiny_net\n"
    "description = A tiny net  # trailing comment\n"
    "format = caffe\n"
    "dir = /models/tiny\n"
    "config = deploy.prototxt\n"
    "weights = tiny.caffemodel\n"
    "input_size = 320 240\n"
    "resize = center_crop\n"
    "interpolation = area\n"
    "mean = 1.5 2 3\n"
    "scale = 0.5\n"
    "channels = rgb\n"
    "blob = conv3\n"
    "blobs = conv2 conv3\n"
    "layer_prefix = p!\n"
    "layer.conv3 = relu3\n"
    "nonnegative = conv3 conv2\n";

TEST(ModelSpec, ParsesEveryKey) {
  const ModelSpec s = ParseModelSpec(kGood, "tiny.model");
  EXPECT_EQ(s.name, "tiny_net");
  EXPECT_EQ(s.description, "A tiny net");
  EXPECT_EQ(s.format, "caffe");
  EXPECT_EQ(s.dir, "/models/tiny");
  EXPECT_EQ(s.config, "deploy.prototxt");
  EXPECT_EQ(s.weights, "tiny.caffemodel");
  EXPECT_EQ(s.input_width, 320);
  EXPECT_EQ(s.input_height, 240);
  EXPECT_EQ(s.resize, ResizeMode::kCenterCrop);
  EXPECT_EQ(s.interpolation, "area");
  EXPECT_EQ(s.mean, (std::vector<double>{1.5, 2, 3}));
  EXPECT_EQ(s.scale, 0.5);
  EXPECT_TRUE(s.swap_rb);
  EXPECT_EQ(s.default_blob, "conv3");
  EXPECT_EQ(s.blobs, (std::vector<std::string>{"conv2", "conv3"}));
  EXPECT_EQ(s.source_file, "tiny.model");
  EXPECT_EQ(s.WeightsPath(), "/models/tiny/tiny.caffemodel");
  EXPECT_EQ(s.ConfigPath(), "/models/tiny/deploy.prototxt");
  EXPECT_EQ(s.LayerFor("conv3"), "relu3");   // explicit
  EXPECT_EQ(s.LayerFor("conv2"), "p!conv2");  // prefix
  EXPECT_TRUE(s.IsNonnegative("conv2"));
  EXPECT_FALSE(s.IsNonnegative("conv1"));
}

TEST(ModelSpec, DefaultsForOptionalKeys) {
  const ModelSpec s = ParseModelSpec("name = m\nformat = onnx\nweights = m.onnx\nblob = out\n", "/specs/m.model");
  EXPECT_EQ(s.dir, "/specs");  // the spec's own folder
  EXPECT_EQ(s.WeightsPath(), "/specs/m.onnx");
  EXPECT_EQ(s.ConfigPath(), "");
  EXPECT_EQ(s.input_width, 227);
  EXPECT_EQ(s.input_height, 227);
  EXPECT_EQ(s.resize, ResizeMode::kPlain);
  EXPECT_EQ(s.interpolation, "linear");
  EXPECT_EQ(s.mean, (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(s.scale, 1.0);
  EXPECT_FALSE(s.swap_rb);
  EXPECT_EQ(s.blobs, (std::vector<std::string>{"out"}));
  EXPECT_EQ(s.LayerFor("out"), "out");
}

// kGood with line `line` (1-based) replaced.
std::string WithLine(int line, const std::string& text) {
  std::string out;
  std::istringstream in(kGood);
  int n = 0;
  for (std::string l; std::getline(in, l);) out += (++n == line ? text : l) + "\n";
  return out;
}

TEST(ModelSpec, ErrorsNameFileAndLine) {
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(5, "colour = red"), "t.model"), "t.model:5:", "unknown key 'colour'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(12, "scale = half"), "t.model"), "t.model:12:", "'half' is not a number");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(12, "scale = 0.5x"), "t.model"), "t.model:12:", "'0.5x'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(12, "scale = -1"), "t.model"), "t.model:12:", "positive");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(11, "mean = 1 2 x"), "t.model"), "t.model:11:", "'x'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(11, "mean = 1 2"), "t.model"), "t.model:11:", "three");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(8, "input_size = 227"), "t.model"), "t.model:8:", "WIDTH HEIGHT");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(8, "input_size = 227 0"), "t.model"), "t.model:8:", "[1, 16384]");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(8, "input_size = 227.9 227"), "t.model"), "t.model:8:", "whole numbers");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(12, "scale = inf"), "t.model"), "t.model:12:", "finite");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(8, "input_size = 22x7 227"), "t.model"), "t.model:8:", "'22x7'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(9, "resize = stretch"), "t.model"), "t.model:9:", "resize");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(10, "interpolation = cubic"), "t.model"), "t.model:10:", "interpolation");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(4, "format = tflite"), "t.model"), "t.model:4:", "'tflite'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(13, "channels = grey"), "t.model"), "t.model:13:", "channels");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(2, "name ="), "t.model"), "t.model:2:", "no value");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(2, "just words"), "t.model"), "t.model:2:", "key = value");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(5, "dir = ${VPR_SHARED_DIR/models"), "t.model"), "t.model:5:",
                   "unterminated");
}

TEST(ModelSpec, MissingRequiredKeysNameFileAndKey) {
  // Missing keys have no line of their own; the message names the file and the key.
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(2, "# no name"), "t.model"), "t.model", "missing 'name'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(4, "# no format"), "t.model"), "t.model", "missing 'format'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(7, "# no weights"), "t.model"), "t.model", "missing 'weights'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(14, "# no blob"), "t.model"), "t.model", "missing 'blob'");
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(6, "# no config"), "t.model"), "t.model", "config");
}

TEST(ModelSpec, ExpandsSharedDirAndOtherVariables) {
  {
    ScopedEnv env("VPR_SHARED_DIR", std::string("/data/shared"));
    EXPECT_EQ(SharedDir(), "/data/shared");
    const ModelSpec s = ParseModelSpec(WithLine(5, "dir = ${VPR_SHARED_DIR}/models/tiny"), "t.model");
    EXPECT_EQ(s.dir, "/data/shared/models/tiny");
    EXPECT_EQ(s.WeightsPath(), "/data/shared/models/tiny/tiny.caffemodel");
  }
  {
    ScopedEnv env("VPR_SHARED_DIR", std::nullopt);  // unset: ../shared
    EXPECT_EQ(SharedDir(), "../shared");
    EXPECT_EQ(ParseModelSpec(WithLine(5, "dir = ${VPR_SHARED_DIR}/m"), "t.model").dir, "../shared/m");
  }
  {
    ScopedEnv env("VPR_TEST_MODEL_ROOT", std::string("/opt/x"));
    EXPECT_EQ(ParseModelSpec(WithLine(5, "dir = ${VPR_TEST_MODEL_ROOT}/a/${VPR_TEST_MODEL_ROOT}"), "t.model").dir,
              "/opt/x/a//opt/x");
  }
  ScopedEnv unset("VPR_TEST_MODEL_ROOT", std::nullopt);
  EXPECT_VPR_ERROR(ParseModelSpec(WithLine(5, "dir = ${VPR_TEST_MODEL_ROOT}/m"), "t.model"), "t.model:5:",
                   "VPR_TEST_MODEL_ROOT");
}

TEST(ModelSpec, ReadFromFile) {
  TempDir dir;
  const std::string path = dir.Write("tiny.model", kGood);
  EXPECT_EQ(ReadModelSpec(path).name, "tiny_net");
  EXPECT_EQ(ReadModelSpec(path).source_file, path);
  EXPECT_VPR_ERROR(ReadModelSpec(dir.File("absent.model")), "absent.model");
  const std::string bad = dir.Write("bad.model", "name = x\nshape = 1\n");
  EXPECT_VPR_ERROR(ReadModelSpec(bad), bad + ":2:", "unknown key 'shape'");
}

TEST(ModelSpec, FindAndListInSpecFolder) {
  TempDir dir;
  dir.Write("beta.model", "name = beta\nformat = onnx\nweights = b.onnx\nblob = y\n");
  dir.Write("alpha.model", "name = alpha\nformat = onnx\nweights = a.onnx\nblob = x\n");
  dir.Write("notes.txt", "not a spec");
  ScopedEnv env("VPR_MODEL_SPECS", dir.path());
  EXPECT_EQ(ModelSpecDir(), dir.path());
  const std::vector<ModelSpec> specs = ListModelSpecs();
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_EQ(specs[0].name, "alpha");  // sorted by name
  EXPECT_EQ(specs[1].name, "beta");
  EXPECT_EQ(FindModelSpec("beta").default_blob, "y");
  EXPECT_EQ(FindModelSpec(dir.File("alpha.model")).name, "alpha");  // by path
  EXPECT_VPR_ERROR(FindModelSpec("gamma"), "unknown model 'gamma'", "alpha", "beta");
  EXPECT_VPR_ERROR(FindModelSpec("gamma.model"), "gamma.model");  // a path that does not exist
}

TEST(ModelSpec, MissingSpecFolder) {
  TempDir dir;
  ScopedEnv env("VPR_MODEL_SPECS", dir.File("absent"));
  EXPECT_VPR_ERROR(ListModelSpecs(), "absent", "VPR_MODEL_SPECS");
}

TEST(ModelSpec, ShippedSpecsAllParse) {
  // CTest sets VPR_MODEL_SPECS to deploy/models; without it the library's compiled-in default is the same.
  const char* env = std::getenv("VPR_MODEL_SPECS");
  if (env) {
    EXPECT_EQ(ModelSpecDir(), env);
  }
  std::printf("spec folder %s (VPR_MODEL_SPECS %s)\n", ModelSpecDir().c_str(), env ? env : "unset");
  const std::vector<ModelSpec> specs = ListModelSpecs();
  ASSERT_FALSE(specs.empty()) << "no .model files in " << ModelSpecDir();
  std::vector<std::string> names;
  for (const ModelSpec& s : specs) {
    SCOPED_TRACE(s.source_file);
    // The file is NAME.model, so FindModelSpec(NAME) finds it again.
    EXPECT_EQ(std::filesystem::path(s.source_file).stem().string(), s.name);
    EXPECT_EQ(FindModelSpec(s.name).source_file, s.source_file);
    EXPECT_FALSE(s.description.empty());
    EXPECT_TRUE(s.format == "caffe" || s.format == "onnx");
    EXPECT_TRUE(std::find(s.blobs.begin(), s.blobs.end(), s.default_blob) != s.blobs.end())
        << "default blob " << s.default_blob << " not among the listed blobs";
    EXPECT_GT(s.input_width, 0);
    names.push_back(s.name);
  }
  const std::string message = testing::ErrorMessage([] { FindModelSpec("no_such_model"); });
  for (const std::string& n : names) EXPECT_TRUE(testing::Contains(message, n)) << message;
  EXPECT_TRUE(std::find(names.begin(), names.end(), "squeezenet1.1_places365") != names.end());
}

TEST(ModelSpec, ShippedSqueezeNetSpec) {
  ScopedEnv env("VPR_SHARED_DIR", std::string("/shared"));
  const ModelSpec s = FindModelSpec("squeezenet1.1_places365");
  EXPECT_EQ(s.format, "caffe");
  EXPECT_EQ(s.dir, "/shared/models/squeezenet1.1_places365");
  EXPECT_EQ(s.default_blob, "fire7/concat");  // the best measured blob (docs/results.md)
  EXPECT_EQ(s.input_width, 227);
  EXPECT_EQ(s.input_height, 227);
  EXPECT_FALSE(s.swap_rb);
}

}  // namespace
}  // namespace vpr
