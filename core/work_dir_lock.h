#pragma once
// One writer per work dir. Two runs on one run.work_dir would write the same files and
// train into the same folders, so every command that writes there holds this lock.
//
// The lock is an flock(2) on <dir>/.motiongpt.lock, which holds the owner's pid, host,
// start time and command for the message another run prints. The kernel drops an flock
// when its process dies, so a lock left by a crashed run (the file is still there) is
// simply taken over, with a warning naming the process that left it.
//
// A process the holder starts for the same work dir joins the lock instead of taking it:
// the holder exports its token in MOTIONGPT_WORK_DIR_LOCK, and a process that finds that
// token in the lock file runs under its ancestor's lock (`pipeline run` and a
// self-launched `finetune` re-execute themselves under mpirun that way). Locks are per
// process and re-entrant: a second WorkDirLock on the same dir in the holder joins too.
#include <string>

namespace mg {

class WorkDirLock {
 public:
  // Takes or joins the lock of `dir` (created if missing). `command` names this run in
  // the lock file ("pipeline run", "vqvae-train"). Throws mg::Error (BadInput, exit 2)
  // naming the holder's pid, host, start time and command when another process holds it.
  WorkDirLock(const std::string& dir, const std::string& command);
  // Releases a lock this object took (the lock file is removed first).
  ~WorkDirLock();
  WorkDirLock(const WorkDirLock&) = delete;
  WorkDirLock& operator=(const WorkDirLock&) = delete;

  // True when this object took the lock, false when it joined a holder's (an ancestor
  // process or an outer WorkDirLock of this process).
  bool took() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

  // Name of the environment variable that carries the holder's token to its children.
  static const char* env_name() { return "MOTIONGPT_WORK_DIR_LOCK"; }

 private:
  std::string path_;  // <dir>/.motiongpt.lock, absolute
  int fd_ = -1;
};

}  // namespace mg
