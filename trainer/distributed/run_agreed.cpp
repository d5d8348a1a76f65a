#include "trainer/distributed/run_agreed.h"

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

}  // namespace mg
