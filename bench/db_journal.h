// The journal part of vpr_bench_db: enrolments per second with durable acknowledgement (each one
// journalled and fdatasynced before Add / AddAll returns), on the disk of a given folder.
#pragma once

#include <cstddef>
#include <string>

#include "db_synthetic.h"

namespace vpr::bench {

// Prints one table: an fdatasync probe (the ceiling of one-at-a-time enrolment), then DurableDatabase
// with one thread adding one at a time, 8 threads at once (group commit), and one thread adding
// batches (what vpr-matcher's dispatcher does with a stream). `enrolments` per row, synthetic
// references of V x K; the files go in a fresh folder under `folder`, removed afterwards.
void RunJournalBench(const SyntheticDescriptors& references, int V, int K, size_t enrolments,
                     const std::string& folder);

}  // namespace vpr::bench
