# tests/cluster: the sbatch scripts of docs/cluster.md on a private single-node Slurm cluster
# (scripts/slurm-local.sh). Skipped, with the reason, where the cluster cannot run (not root,
# Slurm not installed). Its own time limit (180 s) is below TIMEOUT, so that it always stops the
# cluster itself.
add_test(NAME cluster_slurm
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:aerosens> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/slurm_work)
set_tests_properties(cluster_slurm PROPERTIES TIMEOUT 240 SKIP_RETURN_CODE 77)
if(AEROSENS_SANITIZE)
  # The MPI job: Open MPI 4.1 leaves its own allocations at MPI_Finalize (as in sweeps_mpi_test).
  set_tests_properties(cluster_slurm PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
