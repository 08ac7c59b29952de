# aerosens::sweeps — study spec, designs (oat, grid, lhs, morris, sobol), the parallel sweep engine
# (oneTBB), the result store and the sensitivity analysis (Morris, Sobol with bootstrap).
add_library(aerosens_sweeps
  analysis.cc
  config_tree.cc
  designs.cc
  distributions.cc
  engine.cc
  merge.cc
  mpi_launch.cc
  progress.cc
  result_store.cc
  sensitivity.cc
  shard.cc
  sobol_sequence.cc
  study_model.cc
  study_plan.cc
  study_spec.cc)
add_library(aerosens::sweeps ALIAS aerosens_sweeps)
target_include_directories(aerosens_sweeps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerosens_sweeps PUBLIC aerosens::core TBB::tbb PRIVATE aerosens_warnings)
if(AEROSENS_MPI)
  # The MPI backend (sweeps/mpi_backend.h); AEROSENS_HAVE_MPI tells apps/cmd_sweep.cc it exists.
  target_sources(aerosens_sweeps PRIVATE mpi_backend.cc)
  target_link_libraries(aerosens_sweeps PUBLIC MPI::MPI_CXX)
  target_compile_definitions(aerosens_sweeps PUBLIC AEROSENS_HAVE_MPI=1)
endif()
