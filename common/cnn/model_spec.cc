#include "cnn/model_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/input_file.h"
#include "util/check.h"
#include "util/data_dir.h"

namespace vpr {

namespace fs = std::filesystem;

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Words(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> out;
  for (std::string w; is >> w;) out.push_back(w);
  return out;
}

// ${NAME} is replaced by the environment variable; ${VPR_SHARED_DIR} defaults to ../shared.
std::string ExpandVariables(const std::string& s, const std::string& where) {
  std::string out;
  for (size_t i = 0; i < s.size();) {
    if (s.compare(i, 2, "${") == 0) {
      const size_t end = s.find('}', i);
      VPR_CHECK(end != std::string::npos, where, ": unterminated ${ in '", s, "'");
      const std::string var = s.substr(i + 2, end - i - 2);
      const char* value = std::getenv(var.c_str());
      if (var == "VPR_SHARED_DIR") {
        out += SharedDir();
      } else {
        VPR_CHECK(value != nullptr, where, ": environment variable ", var, " is not set");
        out += value;
      }
      i = end + 1;
    } else {
      out += s[i++];
    }
  }
  return out;
}

double ParseNumber(const std::string& v, const std::string& where) {
  try {
    size_t used = 0;
    const double x = std::stod(v, &used);
    VPR_CHECK(used == v.size() && std::isfinite(x), where, ": '", v, "' is not a finite number");
    return x;
  } catch (const std::logic_error&) {
    Fail(where, ": '", v, "' is not a number");
  }
}

}  // namespace

std::string SharedDir() {
  const char* env = std::getenv("VPR_SHARED_DIR");
  return env && *env ? env : "../shared";
}

std::string ModelSpec::WeightsPath() const { return (fs::path(dir) / weights).string(); }
std::string ModelSpec::ConfigPath() const { return config.empty() ? "" : (fs::path(dir) / config).string(); }

std::string ModelSpec::LayerFor(const std::string& blob) const {
  const auto it = layer_for_blob.find(blob);
  return it != layer_for_blob.end() ? it->second : layer_prefix + blob;
}

bool ModelSpec::IsNonnegative(const std::string& blob) const {
  return std::find(nonnegative_blobs.begin(), nonnegative_blobs.end(), blob) != nonnegative_blobs.end();
}

ModelSpec ParseModelSpec(const std::string& text, const std::string& source) {
  ModelSpec spec;
  spec.source_file = source;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = source + ":" + std::to_string(line_no);
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    line = Trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    VPR_CHECK(eq != std::string::npos, where, ": expected 'key = value', got '", line, "'");
    const std::string key = Trim(line.substr(0, eq));
    const std::string value = Trim(line.substr(eq + 1));
    VPR_CHECK(!value.empty(), where, ": key '", key, "' has no value");
    if (key == "name") {
      spec.name = value;
    } else if (key == "description") {
      spec.description = value;
    } else if (key == "format") {
      VPR_CHECK(value == "caffe" || value == "onnx", where, ": format must be 'caffe' or 'onnx', got '", value, "'");
      spec.format = value;
    } else if (key == "dir") {
      spec.dir = ExpandVariables(value, where);
    } else if (key == "weights") {
      spec.weights = value;
    } else if (key == "config") {
      spec.config = value;
    } else if (key == "input_size") {
      const auto w = Words(value);
      VPR_CHECK(w.size() == 2, where, ": input_size needs 'WIDTH HEIGHT'");
      const double width = ParseNumber(w[0], where), height = ParseNumber(w[1], where);
      VPR_CHECK(width >= 1 && height >= 1 && width <= 16384 && height <= 16384 && width == std::floor(width) &&
                    height == std::floor(height),
                where, ": input size must be two whole numbers in [1, 16384], got '", value, "'");
      spec.input_width = static_cast<int>(width);
      spec.input_height = static_cast<int>(height);
    } else if (key == "resize") {
      VPR_CHECK(value == "plain" || value == "center_crop", where, ": resize must be 'plain' or 'center_crop'");
      spec.resize = value == "plain" ? ResizeMode::kPlain : ResizeMode::kCenterCrop;
    } else if (key == "interpolation") {
      VPR_CHECK(value == "linear" || value == "area", where, ": interpolation must be 'linear' or 'area'");
      spec.interpolation = value;
    } else if (key == "mean") {
      const auto w = Words(value);
      VPR_CHECK(w.size() == 3, where, ": mean needs three values");
      for (int i = 0; i < 3; ++i) spec.mean[i] = ParseNumber(w[i], where);
    } else if (key == "scale") {
      spec.scale = ParseNumber(value, where);
      VPR_CHECK(std::isfinite(spec.scale) && spec.scale > 0, where, ": scale must be a positive finite number");
    } else if (key == "channels") {
      VPR_CHECK(value == "bgr" || value == "rgb", where, ": channels must be 'bgr' or 'rgb'");
      spec.swap_rb = value == "rgb";
    } else if (key == "blob") {
      spec.default_blob = value;
    } else if (key == "blobs") {
      spec.blobs = Words(value);
    } else if (key == "layer_prefix") {
      spec.layer_prefix = value;
    } else if (key.rfind("layer.", 0) == 0) {
      spec.layer_for_blob[key.substr(6)] = value;
    } else if (key == "nonnegative") {
      spec.nonnegative_blobs = Words(value);
    } else {
      Fail(where, ": unknown key '", key, "'");
    }
  }
  VPR_CHECK(!spec.name.empty(), source, ": missing 'name'");
  VPR_CHECK(!spec.format.empty(), source, ": missing 'format'");
  VPR_CHECK(!spec.weights.empty(), source, ": missing 'weights'");
  VPR_CHECK(spec.format == "onnx" || !spec.config.empty(), source, ": a caffe model needs 'config' (the prototxt)");
  VPR_CHECK(!spec.default_blob.empty(), source, ": missing 'blob'");
  if (spec.dir.empty()) spec.dir = fs::path(source).parent_path().string();
  if (spec.blobs.empty()) spec.blobs = {spec.default_blob};
  return spec;
}

ModelSpec ReadModelSpec(const std::string& path) {
  // A spec is a few hundred bytes of text: anything far larger is not one, and is not read whole.
  constexpr uint64_t kMaxSpecBytes = 1 << 20;
  const std::vector<uint8_t> bytes = InputFile(path, "model spec '" + path + "'").ReadAll(kMaxSpecBytes);
  return ParseModelSpec(std::string(bytes.begin(), bytes.end()), path);
}

std::string ModelSpecDir() {
  const char* env = std::getenv("VPR_MODEL_SPECS");
  return env && *env ? env : DataDir("models");
}

std::vector<ModelSpec> ListModelSpecs() {
  std::vector<ModelSpec> specs;
  const fs::path dir = ModelSpecDir();
  VPR_CHECK(fs::is_directory(dir), "model spec folder '", dir.string(), "' does not exist (set VPR_MODEL_SPECS)");
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".model") specs.push_back(ReadModelSpec(entry.path().string()));
  std::sort(specs.begin(), specs.end(), [](const ModelSpec& a, const ModelSpec& b) { return a.name < b.name; });
  return specs;
}

ModelSpec FindModelSpec(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       fs::path(name_or_path).extension() == ".model";
  if (is_path) return ReadModelSpec(name_or_path);
  const fs::path candidate = fs::path(ModelSpecDir()) / (name_or_path + ".model");
  if (fs::exists(candidate)) return ReadModelSpec(candidate.string());
  std::string known;
  for (const auto& s : ListModelSpecs()) known += " " + s.name;
  Fail("unknown model '", name_or_path, "'; known models:", known.empty() ? " (none)" : known,
       " (or give the path of a .model file)");
}

}  // namespace vpr
