#pragma once
// MPI for the process, once (issue 27). hypre, which solves the 3-D pressure correction
// (gas/pressure_3d.hpp), is built against OpenMPI on Debian and needs MPI_COMM_WORLD initialized even for one
// process. Whatever uses hypre calls ensure_mpi() first: it initializes MPI if nobody has (no mpirun needed:
// a singleton process) and finalizes it when the process exits (atexit), unless someone else initialized it,
// who then finalizes it too. Nothing else of hotbed touches MPI.
//
// This file and its .cpp are outside hotbed_lib: they are in the hotbed_gas3d library with the hypre solver,
// so that the hotbed binary neither links nor starts MPI until the 3-D gas is wired into the run.

namespace hotbed {

// Initializes MPI once for the process (MPI_THREAD_FUNNELED: OpenMP threads may run between MPI calls, only
// the main thread calls MPI); later calls do nothing. Throws hotbed::Error if MPI_Init fails or if MPI was
// finalized already.
void ensure_mpi();

// Whether ensure_mpi() initialized MPI itself (and so finalizes it at exit).
bool mpi_initialized_here();

}  // namespace hotbed
