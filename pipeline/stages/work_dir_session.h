#pragma once
// What a command that writes into run.work_dir holds while it runs: the work-dir lock
// (core/work_dir_lock.h) and, in the process that took the lock, the work dir's
// persistent hash cache (<work_dir>/.stamps/hash-cache.json, core/file_digest_cache.h).
// In an MPI job only rank 0 takes part: ranks 1.. neither lock nor persist, so
// `mpirun -np 4 motiongpt finetune` locks once, and the ranks of a job that `pipeline
// run` or a self-launched `finetune` started join their launcher's lock.
#include <memory>
#include <string>

#include "core/work_dir_lock.h"
#include "pipeline/config/config.h"

namespace mg {

class WorkDirSession {
 public:
  // Throws mg::Error (exit 2) naming the holder when another run holds the work dir.
  WorkDirSession(const Config& config, const std::string& command);
  // Saves the hash cache, then releases the lock.
  ~WorkDirSession();
  WorkDirSession(const WorkDirSession&) = delete;
  WorkDirSession& operator=(const WorkDirSession&) = delete;

  // Writes the hash cache now (after each stage, so a later failure keeps it).
  void save_hash_cache();

 private:
  std::unique_ptr<WorkDirLock> lock_;  // null on ranks 1..
};

}  // namespace mg
