#include "trainer/training/resume.h"

#include "checkpoints/store/checkpoint_store.h"
#include "core/error.h"

namespace mg {

ResumePolicy parse_resume_policy(const std::string& value, const std::string& field) {
  if (value.empty()) throw bad_input("empty resume policy").field(field).hint("auto | never | a checkpoint directory");
  if (value == "auto") return {ResumePolicy::Kind::Auto, ""};
  if (value == "never") return {ResumePolicy::Kind::Never, ""};
  return {ResumePolicy::Kind::Dir, value};
}

std::optional<std::string> choose_checkpoint(const ResumePolicy& policy, const CheckpointStore& store,
                                             const std::string& field) {
  switch (policy.kind) {
    case ResumePolicy::Kind::Auto:
      return store.latest_valid();
    case ResumePolicy::Kind::Never:
      if (!store.list().empty())
        throw bad_input("resume is 'never' but the run already has checkpoints").file(store.root()).field(field)
            .hint("resume with 'auto', remove " + store.root() + ", or write to another output folder");
      return std::nullopt;
    case ResumePolicy::Kind::Dir: {
      const std::string why = CheckpointStore::verify(policy.dir);
      if (!why.empty())
        throw bad_input("not a valid checkpoint: " + why).file(policy.dir).field(field)
            .hint("resume is auto | never | a checkpoint directory (step-NNNNNN)");
      return policy.dir;
    }
  }
  return std::nullopt;
}

std::optional<std::string> choose_checkpoint(const ResumePolicy& policy, const CheckpointStore& store,
                                             const std::string& field, Communicator& comm) {
  std::string chosen, error;
  int64_t failed = 0;
  if (comm.is_root()) {
    try {
      chosen = choose_checkpoint(policy, store, field).value_or("");
    } catch (const Error& e) {
      failed = 1;
      error = e.what();
    }
  }
  broadcast_int64(comm, failed);
  broadcast_string(comm, error);
  if (failed) throw bad_input(error);
  broadcast_string(comm, chosen);
  if (chosen.empty()) return std::nullopt;
  return chosen;
}

}  // namespace mg
