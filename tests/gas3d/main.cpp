// The 3-D gas tests (issue 27) need MPI for hypre: initialized once here, finalized at exit
// (core/mpi_session.hpp), as the run will do once the 3-D gas is part of it.
#include <gtest/gtest.h>

#include "hotbed/core/mpi_session.hpp"

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    hotbed::ensure_mpi();
    return RUN_ALL_TESTS();
}
