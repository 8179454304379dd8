// The store's search as SuiteSparse:GraphBLAS 7 would run it: references x (V*K) FP32 matrix held by
// row (CSR) whose non-empty word blocks are dense runs of K columns, the query a sparse GrB_Vector,
// scores = GrB_mxv over PLUS_TIMES_FP32, then the same top-k as the store.
extern "C" {  // GraphBLAS.h declares C functions without a C++ guard
#include <GraphBLAS.h>
}

#include <cstdlib>
#include <cstring>

#include "db/top_k.h"
#include "db_engines.h"
#include "util/check.h"

namespace vpr::bench {

namespace {

void Ok(GrB_Info info, const char* what) { VPR_CHECK(info == GrB_SUCCESS, "GraphBLAS: ", what, " failed (", info, ")"); }

class GraphBlasScorer final : public Scorer {
 public:
  explicit GraphBlasScorer(const std::vector<VladDescriptor>& refs) {
    static const bool initialised = [] {
      Ok(GrB_init(GrB_NONBLOCKING), "GrB_init");
      return true;
    }();
    (void)initialised;
    R_ = refs.size();
    V_ = refs[0].V;
    K_ = refs[0].K;
    size_t nnz = 0;
    for (const auto& d : refs) nnz += d.values.size();
    // Arrays handed over to GraphBLAS (its default allocator is malloc), so the build is a move.
    auto* p = static_cast<GrB_Index*>(std::malloc((R_ + 1) * sizeof(GrB_Index)));
    auto* j = static_cast<GrB_Index*>(std::malloc(nnz * sizeof(GrB_Index)));
    auto* x = static_cast<float*>(std::malloc(nnz * sizeof(float)));
    VPR_CHECK(p && j && x, "GraphBLAS: out of memory for ", nnz, " entries");
    size_t at = 0;
    for (size_t r = 0; r < R_; ++r) {
      p[r] = at;
      const auto& d = refs[r];
      for (size_t w = 0; w < d.words.size(); ++w)
        for (int k = 0; k < K_; ++k) j[at + w * K_ + k] = static_cast<GrB_Index>(d.words[w]) * K_ + k;
      std::memcpy(x + at, d.values.data(), d.values.size() * sizeof(float));
      at += d.values.size();
    }
    p[R_] = at;
    nnz_ = nnz;
    Ok(GxB_Matrix_import_CSR(&A_, GrB_FP32, R_, static_cast<GrB_Index>(V_) * K_, &p, &j,
                             reinterpret_cast<void**>(&x), (R_ + 1) * sizeof(GrB_Index), nnz * sizeof(GrB_Index),
                             nnz * sizeof(float), false, false, nullptr),
       "GxB_Matrix_import_CSR");
  }
  ~GraphBlasScorer() override { GrB_Matrix_free(&A_); }

  std::vector<Match> Search(const VladDescriptor& query, int k, int threads) override {
    Ok(GxB_Global_Option_set(GxB_GLOBAL_NTHREADS, threads), "set threads");
    GrB_Vector q = nullptr, w = nullptr;
    const GrB_Index n = static_cast<GrB_Index>(V_) * K_;
    Ok(GrB_Vector_new(&q, GrB_FP32, n), "GrB_Vector_new");
    Ok(GrB_Vector_new(&w, GrB_FP32, R_), "GrB_Vector_new");
    std::vector<GrB_Index> index(query.values.size());
    for (size_t i = 0; i < query.words.size(); ++i)
      for (int c = 0; c < K_; ++c) index[i * K_ + c] = static_cast<GrB_Index>(query.words[i]) * K_ + c;
    Ok(GrB_Vector_build_FP32(q, index.data(), query.values.data(), index.size(), GrB_PLUS_FP32), "build query");
    Ok(GrB_mxv(w, nullptr, nullptr, GrB_PLUS_TIMES_SEMIRING_FP32, A_, q, nullptr), "GrB_mxv");
    GrB_Index got = R_;
    std::vector<GrB_Index> rows(R_);
    std::vector<float> values(R_);
    Ok(GrB_Vector_extractTuples_FP32(rows.data(), values.data(), &got, w), "extractTuples");
    // References sharing no word with the query have no entry: they score 0, as in the store.
    std::vector<float> scores(R_, 0.f);
    for (GrB_Index i = 0; i < got; ++i) scores[rows[i]] = values[i];
    GrB_Vector_free(&q);
    GrB_Vector_free(&w);
    std::vector<Match> all(R_);
    for (size_t i = 0; i < R_; ++i) all[i] = Match{i + 1, scores[i]};
    return SelectTopK(std::move(all), k);
  }

 private:
  GrB_Matrix A_ = nullptr;
  size_t R_ = 0, nnz_ = 0;
  int V_ = 0, K_ = 0;
};

}  // namespace

std::unique_ptr<Scorer> MakeGraphBlasScorer(const std::vector<VladDescriptor>& references) {
  return std::make_unique<GraphBlasScorer>(references);
}

}  // namespace vpr::bench
