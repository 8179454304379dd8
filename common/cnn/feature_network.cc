#include "cnn/feature_network.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "util/check.h"

namespace vpr {

namespace {
void RequireFile(const std::string& path, const std::string& what, const ModelSpec& spec) {
  VPR_CHECK(std::filesystem::is_regular_file(path), "model '", spec.name, "': ", what, " file '", path,
            "' not found (spec ", spec.source_file, "; set VPR_SHARED_DIR or edit 'dir')");
}
}  // namespace

FeatureNetwork::FeatureNetwork(const ModelSpec& spec, const std::string& blob)
    : spec_(spec), blob_(blob.empty() ? spec.default_blob : blob) {
  RequireFile(spec.WeightsPath(), "weights", spec);
  try {
    if (spec.format == "caffe") {
      RequireFile(spec.ConfigPath(), "prototxt", spec);
      net_ = cv::dnn::readNetFromCaffe(spec.ConfigPath(), spec.WeightsPath());
    } else {
      net_ = cv::dnn::readNetFromONNX(spec.WeightsPath());
    }
  } catch (const cv::Exception& e) {
    Fail("model '", spec.name, "': OpenCV could not read ", spec.WeightsPath(), ": ", e.what());
  }
  VPR_CHECK(!net_.empty(), "model '", spec.name, "': OpenCV read an empty network from ", spec.WeightsPath());
  ResolveLayer();
}

FeatureNetwork::FeatureNetwork(cv::dnn::Net net, const ModelSpec& spec, const std::string& blob)
    : spec_(spec), blob_(blob.empty() ? spec.default_blob : blob), net_(std::move(net)) {
  ResolveLayer();
}

void FeatureNetwork::ResolveLayer() {
  layer_ = spec_.LayerFor(blob_);
  if (net_.getLayerId(layer_) < 0) {
    std::string some;
    const auto names = net_.getLayerNames();
    for (size_t i = 0; i < names.size() && i < 40; ++i) some += " " + names[i];
    Fail("model '", spec_.name, "': no blob '", blob_, "' (OpenCV layer '", layer_, "'); layers:", some,
         names.size() > 40 ? " ..." : "");
  }
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

cv::Mat FeatureNetwork::Preprocess(const cv::Mat& image) const {
  VPR_CHECK(!image.empty() && image.rows > 0 && image.cols > 0, "preprocess: empty image");
  VPR_CHECK(image.depth() == CV_8U, "preprocess: expected an 8-bit image, got depth ", image.depth());
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  } else {
    VPR_CHECK(image.channels() == 3, "preprocess: unsupported channel count ", image.channels());
    bgr = image;
  }
  const int interp = spec_.interpolation == "area" ? cv::INTER_AREA : cv::INTER_LINEAR;
  const int W = spec_.input_width, H = spec_.input_height;
  cv::Mat sized;
  if (spec_.resize == ResizeMode::kPlain) {
    cv::resize(bgr, sized, cv::Size(W, H), 0, 0, interp);
  } else {
    const double s = std::max(static_cast<double>(W) / bgr.cols, static_cast<double>(H) / bgr.rows);
    cv::Mat scaled;
    cv::resize(bgr, scaled,
               cv::Size(std::max(W, static_cast<int>(std::lround(bgr.cols * s))),
                        std::max(H, static_cast<int>(std::lround(bgr.rows * s)))),
               0, 0, interp);
    sized = scaled(cv::Rect((scaled.cols - W) / 2, (scaled.rows - H) / 2, W, H));
  }
  return cv::dnn::blobFromImage(sized, spec_.scale, cv::Size(), cv::Scalar(spec_.mean[0], spec_.mean[1], spec_.mean[2]),
                                spec_.swap_rb, /*crop=*/false, CV_32F);
}

FeatureMaps FeatureNetwork::Forward(const cv::Mat& input) {
  cv::Mat out;
  try {
    net_.setInput(input);
    out = net_.forward(layer_);
  } catch (const cv::Exception& e) {
    Fail("model '", spec_.name, "': forward pass to '", blob_, "' failed: ", e.what());
  }
  VPR_CHECK(out.dims == 4 && out.size[0] == 1, "model '", spec_.name, "': blob '", blob_,
            "' has rank ", out.dims, (out.dims >= 1 ? " and batch " + std::to_string(out.size[0]) : std::string()),
            "; a feature blob must be 1 x K x H x W");
  VPR_CHECK(out.type() == CV_32F, "model '", spec_.name, "': blob '", blob_, "' is not float32");
  FeatureMaps maps(out.size[1], out.size[2], out.size[3]);
  const cv::Mat contiguous = out.isContinuous() ? out : out.clone();
  std::copy_n(contiguous.ptr<float>(), maps.data.size(), maps.data.begin());
  if (spec_.IsNonnegative(blob_)) {
    const float lo = *std::min_element(maps.data.begin(), maps.data.end());
    VPR_CHECK(lo >= 0.f, "model '", spec_.name, "': blob '", blob_, "' has minimum ", lo,
              " < 0, but must be read after its in-place ReLU (check 'layer.", blob_, "' in ", spec_.source_file, ")");
  }
  return maps;
}

cv::Mat ReadImage(const std::string& path, uint64_t max_pixels) {
  DecodedImage d = ReadImageFile(path, max_pixels);
  VPR_CHECK(d.ok(), d.error);
  return std::move(d.image);
}

}  // namespace vpr
