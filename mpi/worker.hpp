// A worker rank (every rank but 0): it runs no command, it serves the runs
// rank 0 sends it (worker.cpp). An internal header of mpi/.
#pragma once

namespace navmc::mpi {

/// Serves jobs (blocks of trials) and tasks (sweep points) until kQuit, or
/// until a stop, then waits for rank 0's kQuit: the exit status.
/// @throws MpiFailure when MPI fails outside a job (rank 0 is gone).
int serve();

}  // namespace navmc::mpi
