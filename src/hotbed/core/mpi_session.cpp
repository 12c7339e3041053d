// MPI for the process, once. See mpi_session.hpp.
#include "hotbed/core/mpi_session.hpp"

#include <mpi.h>

#include <cstdlib>

#include "hotbed/core/error.hpp"

namespace hotbed {

namespace {

bool g_initialized_here = false;

void finalize_at_exit() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
}

}  // namespace

void ensure_mpi() {
    int initialized = 0, finalized = 0;
    MPI_Initialized(&initialized);
    MPI_Finalized(&finalized);
    if (finalized) throw Error("MPI was finalized already: the 3-D pressure solve (hypre) cannot start it again");
    if (initialized) return;
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        throw Error("MPI_Init_thread failed: the 3-D pressure solve (hypre) needs MPI, even for one process");
    g_initialized_here = true;
    std::atexit(finalize_at_exit);
}

bool mpi_initialized_here() {
    return g_initialized_here;
}

}  // namespace hotbed
