#include "mpi_world.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "fmt/format.h"

#ifdef ICEDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace icedem::cli {

namespace {
MpiWorld world;

int env_int(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr) return 0;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end != v && n > 0 && n < 1 << 24 ? static_cast<int>(n) : 0;
}
}  // namespace

int launcher_ranks() {
  // OpenMPI's mpirun, MPICH's Hydra (PMI), PMIx launchers and Slurm's srun
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_NTASKS"}) {
    if (const int n = env_int(name); n > 0) return n;
  }
  return 1;
}

MpiSession::MpiSession([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                        std::getenv("PMI_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
#ifdef ICEDEM_HAVE_MPI
  if (!launched) return;
  int provided = 0;
  // the OpenMP threads of a rank make no MPI calls: only its main thread does
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  world.active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world.size);
  MPI_Comm here = MPI_COMM_NULL;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, world.rank, MPI_INFO_NULL, &here);
  MPI_Comm_size(here, &world.size_here);
  MPI_Comm_free(&here);
#else
  if (launched && launcher_ranks() > 1) {
    throw std::runtime_error(fmt::format(
        "started as one of {} ranks, but this icedem was built without MPI (each copy would "
        "write the same files): build it with libopenmpi-dev installed (tools/setup.sh), or "
        "start one process",
        launcher_ranks()));
  }
#endif
}

MpiSession::~MpiSession() {
#ifdef ICEDEM_HAVE_MPI
  if (world.active) MPI_Finalize();
#endif
}

const MpiWorld& mpi_world() { return world; }

void mpi_abort(int code) {
#ifdef ICEDEM_HAVE_MPI
  if (world.active) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

void mpi_barrier() {
#ifdef ICEDEM_HAVE_MPI
  if (world.active) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

int mpi_max(int value) {
#ifdef ICEDEM_HAVE_MPI
  if (world.active) {
    int out = value;
    MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out;
  }
#endif
  return value;
}

int mpi_broadcast(int value) {
#ifdef ICEDEM_HAVE_MPI
  if (world.active) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return value;
}

std::vector<std::string> mpi_gather(const std::string& text) {
#ifdef ICEDEM_HAVE_MPI
  if (world.active) {
    int n = static_cast<int>(text.size());
    std::vector<int> sizes(world.rank == 0 ? static_cast<std::size_t>(world.size) : 0);
    MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets(sizes.size(), 0);
    int total = 0;
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      offsets[k] = total;
      total += sizes[k];
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    MPI_Gatherv(text.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      out.push_back(
          all.substr(static_cast<std::size_t>(offsets[k]), static_cast<std::size_t>(sizes[k])));
    }
    return out;
  }
#endif
  return {text};
}

#ifdef ICEDEM_HAVE_MPI
namespace {
class MpiCommunicator final : public Communicator {
 public:
  [[nodiscard]] int rank() const override { return world.rank; }
  [[nodiscard]] int size() const override { return world.size; }

  std::vector<Bytes> exchange(const std::vector<Bytes>& to) override {
    const auto n = static_cast<std::size_t>(world.size);
    if (to.size() != n) throw std::invalid_argument("exchange: one message per rank");
    std::vector<int> send_counts(n), send_at(n), recv_counts(n), recv_at(n);
    Bytes send;
    for (std::size_t r = 0; r < n; ++r) {
      send_counts[r] = static_cast<int>(to[r].size());
      send_at[r] = static_cast<int>(send.size());
      send.insert(send.end(), to[r].begin(), to[r].end());
    }
    MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int total = 0;
    for (std::size_t r = 0; r < n; ++r) {
      recv_at[r] = total;
      total += recv_counts[r];
    }
    Bytes recv(static_cast<std::size_t>(total));
    MPI_Alltoallv(send.data(), send_counts.data(), send_at.data(), MPI_BYTE, recv.data(),
                  recv_counts.data(), recv_at.data(), MPI_BYTE, MPI_COMM_WORLD);
    return split(recv, recv_counts, recv_at);
  }

  std::vector<Bytes> all_gather(const Bytes& mine) override {
    const auto n = static_cast<std::size_t>(world.size);
    int count = static_cast<int>(mine.size());
    std::vector<int> counts(n), at(n);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int total = 0;
    for (std::size_t r = 0; r < n; ++r) {
      at[r] = total;
      total += counts[r];
    }
    Bytes all(static_cast<std::size_t>(total));
    MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE,
                   MPI_COMM_WORLD);
    return split(all, counts, at);
  }

  double max(double value) override {
    double out = value;
    MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return out;
  }

 private:
  static std::vector<Bytes> split(const Bytes& all, const std::vector<int>& counts,
                                  const std::vector<int>& at) {
    std::vector<Bytes> out(counts.size());
    for (std::size_t r = 0; r < counts.size(); ++r) {
      out[r].assign(all.begin() + at[r], all.begin() + at[r] + counts[r]);
    }
    return out;
  }
};
}  // namespace
#endif

std::unique_ptr<Communicator> mpi_communicator() {
#ifdef ICEDEM_HAVE_MPI
  if (world.active && world.size > 1) return std::make_unique<MpiCommunicator>();
#endif
  return nullptr;
}

}  // namespace icedem::cli
