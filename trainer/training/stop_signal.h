#pragma once
// Graceful stop on SIGTERM / SIGINT (how Slurm preempts a job): the handler only sets a
// flag; a training loop finishes the current step, all ranks agree on the stop (in the
// step's allreduce), rank 0 writes a checkpoint and the process exits kExitStopped
// (core/error.h): "stopped, checkpoint saved, run the same command again to resume". A
// second signal of the same kind falls back to the default action (stop now).
namespace mg {

// Installs the handlers (idempotent).
void install_stop_handlers();
// True once SIGTERM or SIGINT arrived.
bool stop_requested();
// The signal that requested the stop (0 if none), for the log.
int stop_signal_number();

}  // namespace mg
