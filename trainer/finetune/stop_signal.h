#pragma once
// Graceful stop on SIGTERM / SIGINT (how Slurm preempts a job): the handler only sets a
// flag; the training loop finishes the current step, all ranks agree through the step's
// gradient allreduce, rank 0 writes a checkpoint and the job exits 0. A second signal of
// the same kind falls back to the default action (the user insists: stop now).
namespace mg {

// Installs the handlers (idempotent).
void install_stop_handlers();
// True once SIGTERM or SIGINT arrived.
bool stop_requested();
// The signal that requested the stop (0 if none), for the log.
int stop_signal_number();

}  // namespace mg
