#pragma once
/// What MPI ranks of `crawlbench run --mpi` say to each other (mpi_run.cpp holds who says what
/// when): the tags, MPI's lifetime, text messages, and a finished trial as it travels from the
/// rank that ran it to rank 0. MPI is called from each rank's main thread only.

#include <mpi.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "batch/scheduler.hpp"
#include "batch/suite.hpp"

namespace crawlbench::distributed {

/// Point-to-point tags. Rank 0 broadcasts the setup; everything else is one of these.
/// rank -> 0: int32, idle slots wanting trials.
inline constexpr int kTagRequest = 1;
/// 0 -> rank: text, the trials to run (encode_assignment); none = no more work.
inline constexpr int kTagAssign = 2;
/// rank -> 0: "scenario index\n" + record line + trajectory JSON (encode_result).
inline constexpr int kTagResult = 3;
/// rank -> 0: int64, trials this rank ran; it sends nothing more.
inline constexpr int kTagBye = 4;
/// rank -> 0: text; the rank cannot run trials (and says why).
inline constexpr int kTagFailed = 5;

/// At most this many trials in one assignment: keeps the message small enough to be sent
/// eagerly (MPI_Send returns at once), so rank 0 never blocks on a rank that is sending.
inline constexpr size_t kMaxAssign = 64;

/// Throws std::runtime_error naming `what` and MPI's message unless `code` is MPI_SUCCESS.
void check_mpi(int code, const char* what);

/// MPI for the lifetime of the object (if nobody initialised it before).
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Do not finalise MPI: the job is ending and the other ranks may be dead (MPI_Finalize
  /// would wait for them).
  void abandon() { owner_ = false; }

 private:
  bool owner_ = false;
  int rank_ = 0, size_ = 1;
};

/// Rank 0's `text` on every rank.
void broadcast_text(std::string& text, int rank);
/// Sends `text` to rank `to` with `tag` (blocking, MPI_Send).
void send_text(const std::string& text, int to, int tag);
/// Receives the text message `status` (from MPI_Probe) announces.
std::string receive_text(const MPI_Status& status);

/// Receives the one value of `type` the message `status` announces.
template <typename T>
T receive_value(const MPI_Status& status, MPI_Datatype type) {
  T value{};
  check_mpi(MPI_Recv(&value, 1, type, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE),
            "MPI_Recv");
  return value;
}

/// A trial as it travels: "scenario index\n", then (unless it was cancelled) its record line
/// exactly as trials.jsonl holds it, then its trajectory as JSON rows (when recorded).
std::string encode_result(const batch::TrialRef& ref,
                          const std::optional<batch::FinishedTrial>& done);

struct DecodedResult {
  size_t scenario = 0;
  uint64_t index = 0;
  std::optional<batch::FinishedTrial> done;  ///< empty: the trial was cancelled on its rank
};

/// The trial encode_result wrote; throws std::runtime_error for a message it did not write.
DecodedResult decode_result(const std::string& text);

/// Trials handed to a rank: one line per trial, "scenario index", then for each parameter
/// override (a frontier search's values) " key value" with the value exact to the bit (17
/// significant digits). Empty: no more work.
std::string encode_assignment(const std::vector<batch::TrialRef>& refs);
/// The trials encode_assignment wrote, with their ids from `suite`'s scenario names; throws
/// std::runtime_error for a message it did not write or a scenario `suite` does not have.
std::vector<batch::TrialRef> decode_assignment(const std::string& text,
                                               const batch::SuiteSpec& suite);

}  // namespace crawlbench::distributed
