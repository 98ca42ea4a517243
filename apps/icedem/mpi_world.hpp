// The MPI ranks of one icedem command started by mpirun (or srun): which rank this process is,
// how many there are in all and on this machine, and the few collective steps the commands use.
// MPI is started only where a launcher started the process (OpenMPI's, MPICH's and PMIx's
// environment variables), so that a plain `icedem run` neither loads nor waits for it; a build
// without MPI that a launcher started several times refuses to run (each copy would write the
// same files). The library knows nothing of MPI: the commands hand it their rank.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "icedem/engine/communicator.hpp"

namespace icedem::cli {

struct MpiWorld {
  int rank = 0;
  int size = 1;
  int size_here = 1;  // ranks on this machine (sharing its cores)
  bool active = false;
};

// Starts MPI for the lifetime of the object when a launcher started the process; a world of
// one otherwise. Throws std::runtime_error for several ranks of a build without MPI.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// Thrown on the ranks that met no error where another rank did: they stop without a message
// (the failing rank gives it) and with the exit code of bad input.
struct OtherRankFailed {};

// The world of this process (one rank unless an MpiSession started MPI).
const MpiWorld& mpi_world();
// Stops every rank at once with exit code `code` (an error on one rank of a simulation over
// ranks, where the others would wait for it forever).
[[noreturn]] void mpi_abort(int code);
// Waits for every rank.
void mpi_barrier();
// The largest of every rank's value, on every rank.
int mpi_max(int value);
// Rank 0's value, on every rank.
int mpi_broadcast(int value);
// Every rank's text, on rank 0 in rank order (elsewhere empty).
std::vector<std::string> mpi_gather(const std::string& text);
// The world's ranks as the library's Communicator (one simulation over the ranks,
// engine/decomposition.hpp); null in a world of one process.
std::unique_ptr<Communicator> mpi_communicator();
// The number of ranks a launcher asked for, from its environment (1 without one): what a build
// without MPI compares with.
int launcher_ranks();

}  // namespace icedem::cli
