#pragma once
// Which checkpoint a training run continues from. Every recipe takes the same policy:
//   auto    the newest valid checkpoint of the run's store, if any (a damaged newest one
//           is skipped with a warning); none: a fresh start
//   never   a fresh start; the store must be empty (a fresh run must not mix its
//           checkpoints with another run's)
//   <dir>   that checkpoint directory, which must verify
#include <optional>
#include <string>

#include "trainer/distributed/communicator.h"

namespace mg {

class CheckpointStore;

struct ResumePolicy {
  enum class Kind { Auto, Never, Dir };
  Kind kind = Kind::Auto;
  std::string dir;  // for Kind::Dir
};

// Parses "auto" | "never" | a path; mg::Error (BadInput) naming `field` for an empty value.
ResumePolicy parse_resume_policy(const std::string& value, const std::string& field);

// The checkpoint to continue from, or nullopt for a fresh start; mg::Error (BadInput)
// naming `field` when the policy cannot be honoured.
std::optional<std::string> choose_checkpoint(const ResumePolicy& policy, const CheckpointStore& store,
                                             const std::string& field);

// The same, decided on rank 0 and agreed by every rank (collective): every rank returns
// the same directory or throws the same error.
std::optional<std::string> choose_checkpoint(const ResumePolicy& policy, const CheckpointStore& store,
                                             const std::string& field, Communicator& comm);

}  // namespace mg
