# tests/mpi: navmc under mpirun, against the single-process run (mpi_test.sh).
# NAVMC_MPI_REFERENCE: a single-process navmc to compare with (tools/test.sh
# passes the plain build's); default: the MPI build itself, run without mpirun.
set(NAVMC_MPI_REFERENCE "$<TARGET_FILE:navmc>" CACHE STRING "single-process navmc the MPI results must equal")
foreach(mode run sweep sweep_covariance sweep_resume kill interrupt term hang bad)
  add_test(NAME mpi_${mode}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh ${mode} $<TARGET_FILE:navmc> ${MPIEXEC_EXECUTABLE}
            ${NAVMC_MPI_REFERENCE})
  set_tests_properties(mpi_${mode} PROPERTIES TIMEOUT 300)
endforeach()
# Each test runs up to 3 ranks: one at a time on a small machine.
set_tests_properties(mpi_run mpi_sweep mpi_sweep_covariance mpi_sweep_resume mpi_kill mpi_interrupt mpi_term mpi_hang mpi_bad
                     PROPERTIES RUN_SERIAL TRUE)
