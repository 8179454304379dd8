// The scorers the database benchmark compares with the store: a streaming memory-bandwidth probe
// (the ceiling), dense Eigen gemv, FAISS IndexFlatIP (when built with FAISS) and GraphBLAS mxv.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "db/reference_database.h"

namespace vpr::bench {

// Best of `repeats` streaming sums over `bytes` of floats on `threads` threads, in GB/s.
double ProbeBandwidth(size_t bytes, int threads, int repeats);

// An exhaustive scorer over R references (row index = id - 1); Search returns ids as the store does.
class Scorer {
 public:
  virtual ~Scorer() = default;
  virtual std::vector<Match> Search(const VladDescriptor& query, int k, int threads) = 0;
};

// R x V*K dense float matrix; `dense_rows` is row-major, moved in.
std::unique_ptr<Scorer> MakeEigenScorer(std::vector<float> dense_rows, size_t R, size_t dims);
// nullptr when the benchmark was built without FAISS.
std::unique_ptr<Scorer> MakeFaissScorer(const std::vector<float>& dense_rows, size_t R, size_t dims);
// CSR over the same descriptors: each reference's word rows as dense runs of K columns.
std::unique_ptr<Scorer> MakeGraphBlasScorer(const std::vector<VladDescriptor>& references);
// Bytes GraphBLAS holds for the matrix of `nnz` FP32 entries and R rows (values + int64 columns + pointers).
inline size_t GraphBlasBytes(size_t nnz, size_t R) { return nnz * 12 + (R + 1) * 8; }

}  // namespace vpr::bench
