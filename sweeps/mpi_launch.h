// Whether this process was started by an MPI launcher, from the environment the launchers set
// (Open MPI's mpirun: OMPI_COMM_WORLD_SIZE; PMIx, e.g. Slurm's srun --mpi=pmix: PMIX_RANK; PMI-1/2,
// e.g. MPICH or srun --mpi=pmi2: PMI_SIZE). Needs no MPI library, so a build without MPI can
// refuse to run one sweep per rank into the same directory.
#pragma once

namespace aerosens::sweeps {

// The world size announced by the launcher (1 when it does not say), 0 when not launched by one.
int MpiLaunchSize();

}  // namespace aerosens::sweeps
