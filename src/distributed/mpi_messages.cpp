#include "distributed/mpi_messages.hpp"

#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "batch/records.hpp"

namespace crawlbench::distributed {

using batch::FinishedTrial;
using batch::record_line;
using batch::trajectory_from_json;
using batch::trajectory_to_json;
using batch::TrialRef;
using nlohmann::json;

void check_mpi(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string(what) + " failed: " + std::string(text, length));
}

MpiSession::MpiSession() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    // FUNNELED: only the main thread calls MPI; the trial threads never do. Debian's
    // OpenMPI 4.1.4 provides up to MPI_THREAD_MULTIPLE, which this does not need.
    check_mpi(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    owner_ = true;
    if (provided < MPI_THREAD_FUNNELED) {
      throw std::runtime_error("the MPI library provides thread level " + std::to_string(provided) +
                               ", crawlbench --mpi needs MPI_THREAD_FUNNELED");
    }
  }
  // Errors come back as codes (check_mpi throws), so that rank 0 can say what was in flight
  // before the job ends, instead of MPI aborting inside the call.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (owner_) MPI_Finalize();
}

void broadcast_text(std::string& text, int rank) {
  uint64_t size = text.size();
  check_mpi(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (rank != 0) text.resize(size);
  check_mpi(MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD),
            "MPI_Bcast");
}

void send_text(const std::string& text, int to, int tag) {
  check_mpi(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD),
            "MPI_Send");
}

std::string receive_text(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<size_t>(count), '\0');
  check_mpi(MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG,
                     MPI_COMM_WORLD, MPI_STATUS_IGNORE),
            "MPI_Recv");
  return text;
}

std::string encode_result(const TrialRef& ref, const std::optional<FinishedTrial>& done) {
  std::string text = std::to_string(ref.scenario) + " " + std::to_string(ref.index) + "\n";
  if (!done) return text;
  text += record_line(done->record);
  if (!done->trajectory.empty()) {
    text +=
        trajectory_to_json(done->trajectory).dump(-1, ' ', false, json::error_handler_t::replace);
  }
  return text;
}

DecodedResult decode_result(const std::string& text) {
  DecodedResult r;
  const size_t head_end = text.find('\n');
  if (head_end == std::string::npos) throw std::runtime_error("malformed MPI result message");
  std::istringstream head(text.substr(0, head_end));
  head >> r.scenario >> r.index;
  if (head_end + 1 == text.size()) return r;
  const size_t line_end = text.find('\n', head_end + 1);
  if (line_end == std::string::npos) throw std::runtime_error("malformed MPI result record");
  FinishedTrial done;
  done.record = json::parse(text.substr(head_end + 1, line_end - head_end - 1));
  if (line_end + 1 < text.size())
    done.trajectory = trajectory_from_json(json::parse(text.substr(line_end + 1)));
  r.done = std::move(done);
  return r;
}

std::string encode_assignment(const std::vector<TrialRef>& refs) {
  std::ostringstream out;
  out.precision(17);
  for (const TrialRef& ref : refs) {
    out << ref.scenario << " " << ref.index;
    for (const batch::ParameterOverride& o : ref.overrides)
      out << " " << o.key_path << " " << o.value;
    out << "\n";
  }
  return out.str();
}

std::vector<TrialRef> decode_assignment(const std::string& text, const batch::SuiteSpec& suite) {
  std::vector<TrialRef> refs;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    TrialRef ref;
    if (!(fields >> ref.scenario >> ref.index) || ref.scenario >= suite.scenarios.size()) {
      throw std::runtime_error("malformed MPI assignment: '" + line + "'");
    }
    ref.id = batch::trial_id(suite.scenarios[ref.scenario].name, ref.index);
    for (batch::ParameterOverride o; fields >> o.key_path;) {
      if (!(fields >> o.value))
        throw std::runtime_error("malformed MPI assignment: '" + line + "'");
      ref.overrides.push_back(o);
    }
    refs.push_back(std::move(ref));
  }
  return refs;
}

}  // namespace crawlbench::distributed
