// The 3-D gas tests (issue 27) need MPI for hypre: initialized once here, finalized at exit
// (core/mpi_session.hpp), as the run will do once the 3-D gas is part of it. Not when only listing the tests
// (ctest's discovery at build time), which needs no MPI.
#include <gtest/gtest.h>

#include <cstring>

#include "hotbed/core/mpi_session.hpp"

// Under the asan preset (AddressSanitizer): no leak check in this executable. OpenMPI leaves some 3,000 blocks
// allocated at exit, most from its plugins, which MPI_Finalize unloads, so their stacks end in "<unknown
// module>" and no LeakSanitizer suppression can name them. The address and undefined-behaviour checks stay
// on. (A weak hook of the sanitizer runtime; without a sanitizer nothing calls it.)
extern "C" __attribute__((used, visibility("default"))) const char* __asan_default_options() {
    return "detect_leaks=0";
}

int main(int argc, char** argv) {
    bool listing = false;
    for (int a = 1; a < argc; ++a) listing = listing || std::strcmp(argv[a], "--gtest_list_tests") == 0;
    ::testing::InitGoogleTest(&argc, argv);
    if (!listing) hotbed::ensure_mpi();
    return RUN_ALL_TESTS();
}
