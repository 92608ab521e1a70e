// The main of the gtest programs that run LIGGGHTS inside the process (the fix needs MPI even
// on one rank): MPI is initialised around the whole test run, once.
#include <gtest/gtest.h>
#include <mpi.h>

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleTest(&argc, argv);
    const int rc = RUN_ALL_TESTS();
    MPI_Finalize();
    return rc;
}
