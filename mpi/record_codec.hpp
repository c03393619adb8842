// A TrialRecord as a flat byte buffer, for moving trials between MPI ranks
// (mpi/worker.cpp, mpi/trial_scheduler.cpp). The layout fixes every size, so a
// record is record_bytes(layout) bytes: a header of integers, then the doubles
// of every error, variance, NEES and NIS array in layout order, copied bit for bit
// (NaN payloads included), so a decoded record adds to the statistics exactly
// as the original would. No MPI here: the codec is tested in every build.
#pragma once

#include <cstddef>

#include "analysis/metrics/ensemble.hpp"

namespace navmc::mpi {

/// Bytes of one encoded record of this layout.
[[nodiscard]] std::size_t record_bytes(const analysis::EnsembleLayout& layout);

/// Writes the record into out[0, record_bytes(layout)). The record must be sized
/// from the same layout. @throws std::invalid_argument if it is not.
void encode_record(const analysis::TrialRecord& rec, const analysis::EnsembleLayout& layout, std::byte* out);

/// Reads a record written by encode_record into rec (resized from the layout if
/// needed). @throws std::invalid_argument on a malformed header.
void decode_record(const std::byte* in, const analysis::EnsembleLayout& layout, analysis::TrialRecord& rec);

}  // namespace navmc::mpi
