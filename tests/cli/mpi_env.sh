# Sourced by the MPI scripts of tests/cli: mpirun as root (a container, CI) and with more ranks
# than cores, a leak checker that leaves MPI's own allocations alone, and fail().
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0
fail() { echo "FAIL: $*"; exit 1; }
