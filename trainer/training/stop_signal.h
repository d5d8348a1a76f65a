#pragma once
// Graceful stop on SIGTERM / SIGINT (how Slurm preempts a job): the handler only sets a
// flag; a training loop finishes the current step, all ranks agree on the stop (in the
// step's allreduce), rank 0 writes a checkpoint and the process exits kExitStopped
// (core/error.h): "stopped, checkpoint saved, run the same command again to resume". A
// second signal of the same kind falls back to the default action (stop now).
// SIGUSR2 is a stop request too: it is how a stop reaches ranks through mpirun, which
// forwards SIGUSR2 to every rank but answers SIGTERM by killing the job seconds later
// (pipeline/stages/mpi_launch.cpp relays SIGTERM/SIGINT to mpirun as SIGUSR2).
namespace mg {

// Installs the handlers for SIGTERM, SIGINT and SIGUSR2 (idempotent).
void install_stop_handlers();
// True once one of them arrived.
bool stop_requested();
// The signal that requested the stop (0 if none), for the log.
int stop_signal_number();

}  // namespace mg
