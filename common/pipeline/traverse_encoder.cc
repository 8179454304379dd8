#include "pipeline/traverse_encoder.h"

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "cnn/feature_network.h"
#include "util/check.h"
#include "util/progress.h"

namespace vpr {

void ForEachFeatureMaps(const ModelSpec& spec, const std::string& blob, const std::vector<std::string>& images,
                        const TraverseOptions& options,
                        const std::function<void(size_t, const FeatureMaps&)>& per_image) {
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(images.size())));
  // Loaded up front, on this thread, so a bad spec or blob fails before any work starts.
  std::vector<FeatureNetwork> networks;
  networks.reserve(threads);
  for (int t = 0; t < threads; ++t) networks.emplace_back(spec, blob);

  Progress progress(options.label, static_cast<int>(images.size()), options.show_progress);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](FeatureNetwork& net) {
    for (size_t i; !failed && (i = next++) < images.size();) {
      try {
        per_image(i, net.Compute(ReadImage(images[i], options.max_pixels)));
        progress.Tick();
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        const std::string what = e.what();
        // ReadImage already names the file; other failures get it prefixed.
        if (!error) error = std::make_exception_ptr(Error(what.find(images[i]) != std::string::npos ? what : images[i] + ": " + what));
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, std::ref(networks[t]));
  work(networks[0]);
  for (auto& th : pool) th.join();
  progress.Finish();
  if (error) std::rethrow_exception(error);
}

RegionalFeatureSet CollectRegionalFeatures(const ModelSpec& spec, const std::string& blob,
                                           const std::vector<std::string>& images, const RegionOptions& regions,
                                           const TraverseOptions& options) {
  std::vector<RegionalFeatureSet> per(images.size());
  ForEachFeatureMaps(spec, blob, images, options, [&](size_t i, const FeatureMaps& maps) {
    per[i] = ComputeRegionalFeatures(maps, regions);
  });
  RegionalFeatureSet all;
  all.K = per.empty() ? 0 : per[0].K;
  for (const auto& p : per) {
    all.n += p.n;
    all.data.insert(all.data.end(), p.data.begin(), p.data.end());
  }
  return all;
}

std::vector<VladDescriptor> EncodeImages(const ModelSpec& spec, const std::string& blob,
                                         const std::vector<std::string>& images, const PlaceEncoder& encoder,
                                         const TraverseOptions& options, int* all_zero_count,
                                         std::vector<RegionSignature>* signatures) {
  std::vector<VladDescriptor> out(images.size());
  if (signatures) signatures->assign(images.size(), RegionSignature{});
  std::atomic<int> zeros{0};
  ForEachFeatureMaps(spec, blob, images, options, [&](size_t i, const FeatureMaps& maps) {
    bool zero = false;
    if (signatures) {
      PlaceEncoding e = encoder.EncodeWithSignature(maps, &zero);
      out[i] = std::move(e.descriptor);
      (*signatures)[i] = std::move(e.signature);
    } else {
      out[i] = encoder.Encode(maps, &zero);
    }
    zeros += zero;
  });
  if (all_zero_count) *all_zero_count = zeros;
  return out;
}

}  // namespace vpr
