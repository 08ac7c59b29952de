// Whether this process was started by an MPI launcher, from the environment the launchers set
// (Open MPI's mpirun: OMPI_COMM_WORLD_SIZE; PMIx, e.g. Slurm's srun --mpi=pmix: PMIX_RANK; PMI-1/2,
// e.g. MPICH or srun --mpi=pmi2: PMI_SIZE). Needs no MPI library, so a build without MPI can
// refuse to run one sweep per rank into the same directory; and srun's task count, to refuse a
// multi-task step that is no MPI launch.
#pragma once

namespace aerosens::sweeps {

// The world size announced by the launcher (1 when it does not say), 0 when not launched by one.
int MpiLaunchSize();

// The number of tasks of the Slurm job step this process is a task of (SLURM_STEP_NUM_TASKS, set
// by srun), 0 outside a step (a batch script itself is not one). A step of several tasks with no
// MPI launch (MpiLaunchSize() == 0) is `srun` without a PMI plugin the MPI library understands.
int SlurmStepTasks();

}  // namespace aerosens::sweeps
