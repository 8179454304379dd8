#include "db_engines.h"

#include <Eigen/Core>

#include <algorithm>
#include <thread>

#include "bench_stats.h"
#include "db/top_k.h"

#ifdef VPR_BENCH_HAVE_FAISS
#include <faiss/IndexFlat.h>
#include <omp.h>
#endif

namespace vpr::bench {

double ProbeBandwidth(size_t bytes, int threads, int repeats) {
  const size_t n = bytes / sizeof(float);
  std::vector<float> data(n, 1.f);
  volatile float sink = 0.f;
  double best = 0.0;
  for (int r = 0; r < repeats; ++r) {
    std::vector<float> partial(threads, 0.f);
    const Stopwatch clock;
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        const size_t begin = n * t / threads, end = n * (t + 1) / threads;
        float acc[16] = {};
        for (size_t i = begin; i + 16 <= end; i += 16)
          for (int l = 0; l < 16; ++l) acc[l] += data[i + l];
        float s = 0.f;
        for (float a : acc) s += a;
        partial[t] = s;
      });
    for (auto& th : pool) th.join();
    const double ms = clock.ElapsedMs();
    for (float p : partial) sink = sink + p;
    best = std::max(best, static_cast<double>(bytes) / (ms * 1e6));
  }
  return best;
}

namespace {

std::vector<Match> TopOf(const float* scores, size_t R, int k) {
  std::vector<Match> all(R);
  for (size_t i = 0; i < R; ++i) all[i] = Match{i + 1, scores[i]};
  return SelectTopK(std::move(all), k);
}

class EigenScorer final : public Scorer {
 public:
  EigenScorer(std::vector<float> rows, size_t R, size_t dims) : rows_(std::move(rows)), R_(R), dims_(dims) {}
  std::vector<Match> Search(const VladDescriptor& query, int k, int threads) override {
    const std::vector<float> dense = query.ToDense();
    const Eigen::Map<const Eigen::VectorXf> q(dense.data(), dense.size());
    std::vector<float> scores(R_);
    auto part = [&](size_t begin, size_t end) {
      const Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> m(
          rows_.data() + begin * dims_, end - begin, dims_);
      Eigen::Map<Eigen::VectorXf>(scores.data() + begin, end - begin).noalias() = m * q;
    };
    std::vector<std::thread> pool;  // Eigen's gemv is single-threaded: split the rows ourselves
    for (int t = 1; t < threads; ++t) pool.emplace_back(part, R_ * t / threads, R_ * (t + 1) / threads);
    part(0, R_ / threads);
    for (auto& th : pool) th.join();
    return TopOf(scores.data(), R_, k);
  }

 private:
  std::vector<float> rows_;
  size_t R_, dims_;
};

#ifdef VPR_BENCH_HAVE_FAISS
class FaissScorer final : public Scorer {
 public:
  FaissScorer(const std::vector<float>& rows, size_t R, size_t dims) : index_(static_cast<faiss::Index::idx_t>(dims)) {
    index_.add(static_cast<faiss::Index::idx_t>(R), rows.data());
  }
  std::vector<Match> Search(const VladDescriptor& query, int k, int threads) override {
    omp_set_num_threads(threads);
    const std::vector<float> dense = query.ToDense();
    std::vector<float> d(k);
    std::vector<faiss::Index::idx_t> ids(k);
    index_.search(1, dense.data(), k, d.data(), ids.data());
    std::vector<Match> out;
    for (int i = 0; i < k; ++i)
      if (ids[i] >= 0) out.push_back(Match{static_cast<ReferenceId>(ids[i]) + 1, d[i]});
    return out;
  }

 private:
  faiss::IndexFlatIP index_;
};
#endif

}  // namespace

std::unique_ptr<Scorer> MakeEigenScorer(std::vector<float> dense_rows, size_t R, size_t dims) {
  return std::make_unique<EigenScorer>(std::move(dense_rows), R, dims);
}

std::unique_ptr<Scorer> MakeFaissScorer([[maybe_unused]] const std::vector<float>& dense_rows,
                                        [[maybe_unused]] size_t R, [[maybe_unused]] size_t dims) {
#ifdef VPR_BENCH_HAVE_FAISS
  return std::make_unique<FaissScorer>(dense_rows, R, dims);
#else
  return nullptr;
#endif
}

}  // namespace vpr::bench
