// A query's score against every reference, laid out as sequence matching reads it: one row per
// reference source, indexed by frame (decision/sequence_matcher.h). What
// ReferenceDatabase::SearchAndScoreAll fills from the same pass (and the same floats) as its top-k.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vpr {

using ReferenceId = uint64_t;

// One query's scores against the references of one source, indexed by frame: scores[i] belongs to
// the reference at frame first_frame + i; NaN where the source holds no reference at that frame (or
// the query's search parameters leave it out).
struct SourceScores {
  std::string source;
  int64_t first_frame = 0;
  std::vector<float> scores;
};

// Rows wider than this many frames are not built: a source whose eligible references span more
// frames (sparse frame numbers) is left out of the rows and counted in `skipped_sources`, so one
// query never allocates more than 4 MiB per source.
constexpr int64_t kMaxScoreRowFrames = int64_t{1} << 20;

// Every eligible reference's score, by source (sources in the order they were first enrolled; only
// those with an eligible reference). ids[s][i] is the reference scored at rows[s].scores[i] (0 where
// none). Two references of one source at one frame share a cell: the higher score is kept (ties: the
// lower id), with its id.
struct ScoresBySource {
  std::vector<SourceScores> rows;
  std::vector<std::vector<ReferenceId>> ids;  // parallel to rows
  std::vector<std::string> skipped_sources;   // eligible references left out: frame span over kMaxScoreRowFrames
};

}  // namespace vpr
