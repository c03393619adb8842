#include "mpi/record_codec.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace navmc::mpi {
namespace {

// Header: magic, trial, status, diverged_epoch, nis_count, rejected_updates, saturated_samples.
constexpr std::int64_t kMagic = 0x6e61766d63726563;  // "navmcrec"
constexpr std::size_t kHeaderWords = 7;

std::size_t payload_doubles(const analysis::EnsembleLayout& L) {
  const auto K = static_cast<std::size_t>(L.epochs());
  std::size_t n = 0;
  for (const auto& g : L.groups) n += 2 * K * static_cast<std::size_t>(g.dim);  // error + variance
  n += K * L.nees.size();
  n += 2 * static_cast<std::size_t>(L.nis_capacity);  // nis + nis_time
  n += K * L.events.size();                           // event counts (int64, the size of a double)
  n += 2 * L.events.size();                           // event NIS sums and their dof (int64)
  return n;
}

void check_sizes(const analysis::TrialRecord& r, const analysis::EnsembleLayout& L) {
  bool ok = r.error.size() == L.groups.size() && r.variance.size() == L.groups.size() &&
            r.nees.size() == L.nees.size() && r.nis.size() == L.nis_capacity && r.nis_time.size() == L.nis_capacity;
  for (std::size_t g = 0; ok && g < L.groups.size(); ++g)
    ok = r.error[g].rows() == L.epochs() && r.error[g].cols() == L.groups[g].dim &&
         r.variance[g].rows() == L.epochs() && r.variance[g].cols() == L.groups[g].dim;
  for (std::size_t b = 0; ok && b < L.nees.size(); ++b) ok = r.nees[b].size() == L.epochs();
  ok = ok && r.events.rows() == L.epochs() && r.events.cols() == static_cast<Eigen::Index>(L.events.size());
  ok = ok && r.event_nis.size() == static_cast<Eigen::Index>(L.events.size()) &&
       r.event_nis_dof.size() == static_cast<Eigen::Index>(L.events.size());
  if (!ok) throw std::invalid_argument("encode_record: the record does not match the layout");
}

struct Writer {
  std::byte* p;
  void words(const double* src, Eigen::Index n) {
    if (n == 0) return;  // an empty block may have no storage (memcpy needs a non-null source)
    const auto bytes = static_cast<std::size_t>(n) * sizeof(double);
    std::memcpy(p, src, bytes);
    p += bytes;
  }
  void word(std::int64_t v) {
    std::memcpy(p, &v, sizeof v);
    p += sizeof v;
  }
  void ints(const std::int64_t* src, Eigen::Index n) {
    if (n == 0) return;  // no events: the matrix has no storage
    const auto bytes = static_cast<std::size_t>(n) * sizeof(std::int64_t);
    std::memcpy(p, src, bytes);
    p += bytes;
  }
};

struct Reader {
  const std::byte* p;
  void words(double* dst, Eigen::Index n) {
    if (n == 0) return;
    const auto bytes = static_cast<std::size_t>(n) * sizeof(double);
    std::memcpy(dst, p, bytes);
    p += bytes;
  }
  std::int64_t word() {
    std::int64_t v = 0;
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    return v;
  }
  void ints(std::int64_t* dst, Eigen::Index n) {
    if (n == 0) return;
    const auto bytes = static_cast<std::size_t>(n) * sizeof(std::int64_t);
    std::memcpy(dst, p, bytes);
    p += bytes;
  }
};

}  // namespace

std::size_t record_bytes(const analysis::EnsembleLayout& layout) {
  return kHeaderWords * sizeof(std::int64_t) + payload_doubles(layout) * sizeof(double);
}

void encode_record(const analysis::TrialRecord& rec, const analysis::EnsembleLayout& layout, std::byte* out) {
  check_sizes(rec, layout);
  Writer w{out};
  w.word(kMagic);
  w.word(rec.trial);
  w.word(static_cast<std::int64_t>(rec.status));
  w.word(rec.diverged_epoch);
  w.word(rec.nis_count);
  w.word(rec.rejected_updates);
  w.word(rec.saturated_samples);
  for (std::size_t g = 0; g < layout.groups.size(); ++g) {  // row-major, contiguous
    w.words(rec.error[g].data(), rec.error[g].size());
    w.words(rec.variance[g].data(), rec.variance[g].size());
  }
  for (const auto& v : rec.nees) w.words(v.data(), v.size());
  w.words(rec.nis.data(), rec.nis.size());
  w.words(rec.nis_time.data(), rec.nis_time.size());
  w.ints(rec.events.data(), rec.events.size());
  w.words(rec.event_nis.data(), rec.event_nis.size());
  w.ints(rec.event_nis_dof.data(), rec.event_nis_dof.size());
}

void decode_record(const std::byte* in, const analysis::EnsembleLayout& layout, analysis::TrialRecord& rec) {
  bool sized = true;
  try {
    check_sizes(rec, layout);
  } catch (const std::invalid_argument&) {
    sized = false;
  }
  if (!sized) rec.resize(layout);
  Reader r{in};
  if (r.word() != kMagic) throw std::invalid_argument("decode_record: not an encoded trial record");
  const std::int64_t trial = r.word(), status = r.word(), epoch = r.word(), nis_count = r.word();
  if (status != static_cast<std::int64_t>(analysis::TrialStatus::ok) &&
      status != static_cast<std::int64_t>(analysis::TrialStatus::diverged))
    throw std::invalid_argument("decode_record: bad status " + std::to_string(status));
  if (nis_count < 0 || nis_count > layout.nis_capacity)
    throw std::invalid_argument("decode_record: NIS count " + std::to_string(nis_count) + " beyond the capacity");
  rec.trial = static_cast<int>(trial);
  rec.status = static_cast<analysis::TrialStatus>(status);
  rec.diverged_epoch = static_cast<int>(epoch);
  rec.nis_count = static_cast<int>(nis_count);
  rec.rejected_updates = r.word();
  rec.saturated_samples = r.word();
  for (std::size_t g = 0; g < layout.groups.size(); ++g) {
    r.words(rec.error[g].data(), rec.error[g].size());
    r.words(rec.variance[g].data(), rec.variance[g].size());
  }
  for (auto& v : rec.nees) r.words(v.data(), v.size());
  r.words(rec.nis.data(), rec.nis.size());
  r.words(rec.nis_time.data(), rec.nis_time.size());
  r.ints(rec.events.data(), rec.events.size());
  r.words(rec.event_nis.data(), rec.event_nis.size());
  r.ints(rec.event_nis_dof.data(), rec.event_nis_dof.size());
}

}  // namespace navmc::mpi
