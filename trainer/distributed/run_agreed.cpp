#include "trainer/distributed/run_agreed.h"

#include <spdlog/spdlog.h>

#include <optional>

#include "core/error.h"

namespace mg {

void run_agreed(Communicator& comm, const std::function<void()>& fn) {
  int64_t code = 0;
  std::optional<Error> mine;
  try {
    fn();
  } catch (const Error& e) {
    mine = e;
    code = e.exit_code();
  } catch (const std::exception& e) {
    mine = internal_error(e.what());
    code = kExitInternal;
  }
  comm.allreduce_max(&code, 1);
  if (mine) throw *mine;
  if (code == kExitBadInput) throw bad_input("another rank rejected the input (see its message)");
  if (code != kExitOk) throw internal_error("another rank failed (see its message)");
}

void end_job_on_error(Communicator& comm, const std::exception& e) {
  if (comm.size() <= 1) return;
  const Error* err = dynamic_cast<const Error*>(&e);
  spdlog::error("rank {}: {}{}", comm.rank(), err ? "" : "internal error: ", e.what());
  comm.abort(err ? err->exit_code() : kExitInternal);
}

}  // namespace mg
