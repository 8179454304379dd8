// vpr_bench_db: exact scoring at fleet scale. Synthetic references with the sparsity of real Gardens
// Point descriptors (V=128, K=384) in the store (float and half precision), against dense Eigen,
// FAISS IndexFlatIP and GraphBLAS on the same vectors, with a memory-bandwidth probe as the ceiling.
// Targets: store >= 60 % of the probe, R=100k <= 100 ms per query on 2 threads, >= 10x faster than
// dense Eigen and FAISS at R <= 10k with the same top-10 (docs/scoring.md).
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "bench_stats.h"
#include "db/inverted_word_store.h"
#include "db_engines.h"
#include "db_gardens_point.h"
#include "db_journal.h"
#include "db_synthetic.h"
#include "io/descriptor_file.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace vpr::bench {
namespace {

constexpr int kV = 128, kK = 384, kTop = 10;
constexpr double kNearTie = 1e-6;

// Exact (double) dot product; `abs` (optional) receives sum |a_i b_i|, the scale of any rounding.
double ExactScore(const VladDescriptor& a, const VladDescriptor& b, double* abs = nullptr) {
  double s = 0.0, m = 0.0;
  size_t i = 0, j = 0;
  while (i < a.words.size() && j < b.words.size()) {
    if (a.words[i] < b.words[j]) { ++i; continue; }
    if (b.words[j] < a.words[i]) { ++j; continue; }
    for (int k = 0; k < a.K; ++k) {
      const double p = static_cast<double>(a.values[i * a.K + k]) * b.values[j * b.K + k];
      s += p;
      m += std::abs(p);
    }
    ++i, ++j;
  }
  if (abs) *abs = m;
  return s;
}

struct Row {
  std::string engine;
  size_t R = 0;
  int threads = 1;
  double ms = 0, bytes_per_ref = 0, bytes_read = 0;
  std::string top10;
};

class Bench {
 public:
  Bench(SyntheticDescriptors data, int queries, double probe1, double probe2)
      : data_(std::move(data)), n_queries_(queries), probe_{probe1, probe2} {}

  void RunSize(size_t R, size_t dense_max, size_t graphblas_max) {
    std::vector<VladDescriptor> queries;
    for (int q = 0; q < n_queries_; ++q) queries.push_back(data_.Query(q, (q * 7919u) % R));
    std::vector<std::vector<Match>> baseline;
    for (bool half : {false, true}) RunStore(R, half, queries, &baseline);
    if (R <= std::max(dense_max, graphblas_max)) {
      std::vector<VladDescriptor> refs(R);
      for (size_t i = 0; i < R; ++i) refs[i] = data_.Reference(i);
      size_t nnz = 0;
      for (const auto& d : refs) nnz += d.values.size();
      if (R <= graphblas_max) {
        const Stopwatch clock;
        auto gb = MakeGraphBlasScorer(refs);
        std::printf("  (GraphBLAS matrix built in %.1f s)\n", clock.ElapsedMs() / 1e3);
        const double gb_bytes = static_cast<double>(GraphBlasBytes(nnz, R));
        RunScorer("GraphBLAS mxv", gb.get(), R, gb_bytes / R, gb_bytes, refs, queries, baseline);
      }
      if (R <= dense_max) {
        const size_t dims = size_t{kV} * kK;
        std::vector<float> dense(R * dims, 0.f);
        for (size_t i = 0; i < R; ++i) {
          const auto& d = refs[i];
          for (size_t w = 0; w < d.words.size(); ++w)
            std::copy_n(&d.values[w * kK], kK, &dense[i * dims + static_cast<size_t>(d.words[w]) * kK]);
        }
        auto faiss = MakeFaissScorer(dense, R, dims);
        const double bytes = static_cast<double>(dims) * sizeof(float);
        if (faiss) RunScorer("FAISS IndexFlatIP", faiss.get(), R, bytes, bytes * R, refs, queries, baseline);
        faiss.reset();
        auto eigen = MakeEigenScorer(std::move(dense), R, dims);
        RunScorer("dense Eigen gemv", eigen.get(), R, bytes, bytes * R, refs, queries, baseline);
      }
    }
  }

 private:
  void RunStore(size_t R, bool half, const std::vector<VladDescriptor>& queries,
                std::vector<std::vector<Match>>* baseline) {
    DatabaseOptions options;
    options.vocabulary_id = "synthetic";
    options.V = kV;
    options.K = kK;
    options.threads = 2;
    options.half_precision = half;
    InvertedWordStore store(options);
    std::vector<size_t> rows_of_word(kV, 0);
    const Stopwatch clock;
    for (size_t i = 0; i < R; ++i) {
      const VladDescriptor d = data_.Reference(i);
      for (WordId u : d.words) ++rows_of_word[u];
      store.Add(ReferenceInfo{}, d);
    }
    std::printf("  (store %s R=%zu built in %.1f s)\n", half ? "fp16" : "fp32", R, clock.ElapsedMs() / 1e3);
    double read = 0;
    for (const auto& q : queries)
      for (WordId u : q.words) read += static_cast<double>(rows_of_word[u]) * kK * (half ? 2 : 4);
    read /= static_cast<double>(queries.size());
    SearchParams params;
    params.k = kTop;
    std::vector<std::vector<Match>> tops;
    for (int threads : {1, 2}) {
      cv::setNumThreads(threads);  // the store runs its row split through cv::parallel_for_
      store.Search(queries[0], params);  // warm-up
      std::vector<double> ms;
      tops.clear();
      for (const auto& q : queries) {
        const Stopwatch t;
        tops.push_back(store.Search(q, params));
        ms.push_back(t.ElapsedMs());
      }
      Row row{half ? "store fp16 (ours)" : "store fp32 (ours)", R, threads, Summarize(ms).median,
              static_cast<double>(store.memory_bytes()) / R, read, ""};
      row.top10 = half ? Compare(*baseline, tops, queries, R) : "(baseline)";
      Print(row);
    }
    cv::setNumThreads(-1);
    if (!half) *baseline = tops;
  }

  void RunScorer(const std::string& name, Scorer* scorer, size_t R, double bytes_per_ref, double read,
                 const std::vector<VladDescriptor>& refs, const std::vector<VladDescriptor>& queries,
                 const std::vector<std::vector<Match>>& baseline) {
    for (int threads : {1, 2}) {
      scorer->Search(queries[0], kTop, threads);
      std::vector<double> ms;
      std::vector<std::vector<Match>> tops;
      for (const auto& q : queries) {
        const Stopwatch t;
        tops.push_back(scorer->Search(q, kTop, threads));
        ms.push_back(t.ElapsedMs());
      }
      Print(Row{name, R, threads, Summarize(ms).median, bytes_per_ref, read, CompareWith(baseline, tops, queries, refs)});
    }
  }

  // "yes" when every query's top-10 ids are those of the fp32 store in the same order; "yes (near-ties)"
  // when they differ only where the two references' exact (double) scores are within 1e-6, plus, for
  // the fp16 store (`half`), the binary16 rounding bound of both scores (2^-11 sum |q r| each).
  std::string CompareWith(const std::vector<std::vector<Match>>& base, const std::vector<std::vector<Match>>& other,
                          const std::vector<VladDescriptor>& queries, const std::vector<VladDescriptor>& refs,
                          bool half = false) {
    int swapped = 0, wrong = 0;
    for (size_t q = 0; q < base.size(); ++q) {
      if (base[q].size() != other[q].size()) { ++wrong; continue; }
      for (size_t i = 0; i < base[q].size(); ++i) {
        if (base[q][i].id == other[q][i].id) continue;
        double abs_a = 0, abs_b = 0;
        const double a = ExactScore(queries[q], refs[base[q][i].id - 1], &abs_a);
        const double b = ExactScore(queries[q], refs[other[q][i].id - 1], &abs_b);
        const double tolerance = kNearTie + (half ? std::ldexp(abs_a + abs_b, -11) : 0.0);
        (std::abs(a - b) <= tolerance ? swapped : wrong)++;
      }
    }
    if (wrong) return "NO (" + std::to_string(wrong) + " ranks differ)";
    return swapped ? "yes (" + std::to_string(swapped) + " near-tie swaps" + (half ? ", within fp16 bound)" : ")")
                   : "yes";
  }
  std::string Compare(const std::vector<std::vector<Match>>& base, const std::vector<std::vector<Match>>& other,
                      const std::vector<VladDescriptor>& queries, size_t R) {
    std::vector<VladDescriptor> refs(R);  // only those named in either list are needed
    for (size_t q = 0; q < base.size(); ++q)
      for (const auto* list : {&base[q], &other[q]})
        for (const Match& m : *list)
          if (refs[m.id - 1].words.empty()) refs[m.id - 1] = data_.Reference(m.id - 1);
    return CompareWith(base, other, queries, refs, true);
  }

  void Print(const Row& r) {
    const double gbs = r.bytes_read / (r.ms * 1e6);
    std::printf("%-19s %7zu %2d %10.3f %10.0f %10.1f %8.2f %6.0f%%  %s\n", r.engine.c_str(), r.R, r.threads, r.ms,
                r.bytes_per_ref, r.bytes_read / 1e6, gbs, 100.0 * gbs / probe_[r.threads - 1], r.top10.c_str());
    std::fflush(stdout);
  }

  SyntheticDescriptors data_;
  int n_queries_;
  double probe_[2];
};

// What the benchmark is told.
struct DbBenchSettings {
  std::vector<size_t> sizes = {1000, 10000, 100000};  // --sizes LIST: reference counts
  int queries = 21;                                   // --queries Q: queries timed per row
  size_t dense_max = 10000;                           // --dense-max R: largest R for dense Eigen and FAISS
  size_t graphblas_max = 10000;                       // --graphblas-max R: largest R for GraphBLAS
  std::string descriptors;        // --descriptors FILE: the word statistics of this descriptor file (V=128)
  bool no_gardens_point = false;  // --no-gardens-point: uniform 22 words instead of Gardens Point's statistics
  bool auc = false;               // --auc: also the float vs half AUC-PR on Gardens Point (encodes 3 traverses)
  int iterations = 30;            // --iterations I: k-means iterations for the vocabularies
  int journal = 3000;             // --journal N: enrolments per row of the durable-enrolment table; 0 = skip
  std::string journal_dir = std::filesystem::temp_directory_path().string();  // --journal-dir DIR: the disk measured
};

void Bind(CLI::App& app, DbBenchSettings* s) {
  app.add_option("--sizes", s->sizes, "reference counts")
      ->type_name("LIST")
      ->delimiter(',')
      ->check(InRange(1, 100000000));
  app.add_option("--queries", s->queries, "queries timed per row")->type_name("Q")->check(InRange(1, 100000));
  app.add_option("--dense-max", s->dense_max, "largest R for dense Eigen and FAISS")->type_name("R");
  app.add_option("--graphblas-max", s->graphblas_max, "largest R for GraphBLAS")->type_name("R");
  app.add_option("--descriptors", s->descriptors, "take the word statistics from this descriptor file (V=128)")
      ->type_name("FILE")
      ->check(InputFile());
  app.add_flag("--no-gardens-point", s->no_gardens_point,
               "do not encode Gardens Point for the statistics (uniform 22 words)");
  app.add_flag("--auc", s->auc, "also the float vs half AUC-PR on Gardens Point (encodes 3 traverses)");
  app.add_option("--iterations", s->iterations, "k-means iterations for the vocabularies")->type_name("I");
  app.add_option("--journal", s->journal, "enrolments per row of the durable-enrolment table; 0 = skip")
      ->type_name("N")
      ->check(InRange(0, 100000000));
  app.add_option("--journal-dir", s->journal_dir, "folder on the disk to measure")
      ->type_name("DIR")
      ->check(InputFolder());
}

int Main(const DbBenchSettings& settings) {
  const std::vector<size_t>& sizes = settings.sizes;
  const int iterations = settings.iterations;
  const bool auc = settings.auc;

  WordStatistics stats = UniformWordStatistics(kV, 22);
  GardensPointDescriptors gp;
  if (!settings.descriptors.empty()) {
    const DescriptorSet set = ReadDescriptorSet(settings.descriptors);
    VPR_CHECK(set.V == kV, "vpr_bench_db: descriptors of V=", set.V, ", the benchmark models V=", kV);
    stats = MeasureWordStatistics(set.descriptors, settings.descriptors);
  } else if (!settings.no_gardens_point || auc) {
    std::string why_not;
    const Stopwatch clock;
    gp = EncodeGardensPoint(iterations, auc, &why_not);
    if (why_not.empty()) {
      stats = MeasureWordStatistics(gp.day_left, "Gardens Point day_left, V=128 vocabulary from day_right");
      std::printf("Gardens Point encoded in %.0f s (vocabulary %s)\n", clock.ElapsedMs() / 1e3, gp.vocabulary.c_str());
    } else {
      std::printf("Gardens Point skipped (%s): uniform word statistics\n", why_not.c_str());
    }
  }
  double mean_words = 0, max_pop = 0, sum_sq = 0, sum = 0;
  for (int n : stats.word_counts) mean_words += static_cast<double>(n) / stats.word_counts.size();
  for (double p : stats.popularity) max_pop = std::max(max_pop, p), sum_sq += p * p, sum += p;
  const auto [lo, hi] = std::minmax_element(stats.word_counts.begin(), stats.word_counts.end());
  std::printf("Word statistics: %s; words per descriptor mean %.1f (min %d, max %d); most popular word in %.0f %% "
              "of descriptors; a query word's block holds on average %.1f %% of the references\n",
              stats.origin.c_str(), mean_words, *lo, *hi, 100 * max_pop, 100 * sum_sq / sum);

  const double probe1 = ProbeBandwidth(size_t{1} << 30, 1, 5), probe2 = ProbeBandwidth(size_t{1} << 30, 2, 5);
  std::printf("Memory-bandwidth probe (streaming float sum over 1 GiB, best of 5): 1 thread %.2f GB/s, 2 threads "
              "%.2f GB/s\n\n",
              probe1, probe2);
  std::printf("%-19s %7s %2s %10s %10s %10s %8s %7s  %s\n", "engine", "R", "th", "ms/query", "B/ref", "MB read",
              "GB/s", "%probe", "top-10 identical to store fp32");
  const SyntheticDescriptors references(stats, kV, kK, 20261215);
  Bench bench(references, settings.queries, probe1, probe2);
  for (size_t R : sizes) bench.RunSize(R, settings.dense_max, settings.graphblas_max);
  if (settings.journal > 0)
    RunJournalBench(references, kV, kK, static_cast<size_t>(settings.journal), settings.journal_dir);
  if (auc && !gp.night_right.empty()) PrintHalfPrecisionAuc(gp);
  return 0;
}

}  // namespace
}  // namespace vpr::bench

int main(int argc, char** argv) {
  CLI::App app{
      "Exact scoring at fleet scale: the store (fp32 / fp16) against dense Eigen, FAISS and GraphBLAS on "
      "the same synthetic references, and durable enrolment (docs/scoring.md).",
      "vpr_bench_db"};
  vpr::SetUpCommandLine(app);
  vpr::bench::DbBenchSettings settings;
  vpr::bench::Bind(app, &settings);
  return vpr::RunMain(app, argc, argv, [&] { return vpr::bench::Main(settings); });
}
