#include "mpi_world.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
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

  // The bytes travel as 8-byte words (each message padded to whole words, its byte length sent
  // beside it), so that MPI's int counts and displacements reach 16 GiB, not 2 GiB: a checkpoint's
  // gather of several million particles onto rank 0 passes the 2 GiB.
  std::vector<Bytes> exchange(const std::vector<Bytes>& to) override {
    const auto n = static_cast<std::size_t>(world.size);
    if (to.size() != n) throw std::invalid_argument("exchange: one message per rank");
    std::vector<std::uint64_t> send_bytes(n), recv_bytes(n);
    for (std::size_t r = 0; r < n; ++r) send_bytes[r] = to[r].size();
    MPI_Alltoall(send_bytes.data(), 1, MPI_UINT64_T, recv_bytes.data(), 1, MPI_UINT64_T,
                 MPI_COMM_WORLD);
    std::vector<int> send_words(n), send_at(n), recv_words(n), recv_at(n);
    const std::vector<std::uint64_t> send = pack(to, send_words, send_at);
    std::vector<std::uint64_t> recv(layout(recv_bytes, recv_words, recv_at));
    MPI_Alltoallv(send.data(), send_words.data(), send_at.data(), MPI_UINT64_T, recv.data(),
                  recv_words.data(), recv_at.data(), MPI_UINT64_T, MPI_COMM_WORLD);
    return unpack(recv, recv_bytes, recv_at);
  }

  std::vector<Bytes> all_gather(const Bytes& mine) override {
    const auto n = static_cast<std::size_t>(world.size);
    std::uint64_t bytes = mine.size();
    std::vector<std::uint64_t> all_bytes(n);
    MPI_Allgather(&bytes, 1, MPI_UINT64_T, all_bytes.data(), 1, MPI_UINT64_T, MPI_COMM_WORLD);
    std::vector<int> own_words(1), own_at(1), words(n), at(n);
    const std::vector<std::uint64_t> send = pack({mine}, own_words, own_at);
    std::vector<std::uint64_t> all(layout(all_bytes, words, at));
    MPI_Allgatherv(send.data(), own_words[0], MPI_UINT64_T, all.data(), words.data(), at.data(),
                   MPI_UINT64_T, MPI_COMM_WORLD);
    return unpack(all, all_bytes, at);
  }

  double max(double value) override {
    double out = value;
    MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return out;
  }

 private:
  static int words_of(std::uint64_t bytes) {
    const std::uint64_t w = (bytes + 7) / 8;
    if (w > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
      throw std::length_error(fmt::format("an MPI message of {} bytes: over 16 GiB", bytes));
    }
    return static_cast<int>(w);
  }
  // Word counts and offsets for messages of these byte lengths; returns the total in words.
  static std::size_t layout(const std::vector<std::uint64_t>& bytes, std::vector<int>& words,
                            std::vector<int>& at) {
    std::uint64_t total = 0;
    for (std::size_t r = 0; r < bytes.size(); ++r) {
      words[r] = words_of(bytes[r]);
      if (total > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
        throw std::length_error("MPI messages over 16 GiB in all");
      }
      at[r] = static_cast<int>(total);
      total += static_cast<std::uint64_t>(words[r]);
    }
    return static_cast<std::size_t>(total);
  }
  static std::vector<std::uint64_t> pack(const std::vector<Bytes>& messages,
                                         std::vector<int>& words, std::vector<int>& at) {
    std::vector<std::uint64_t> bytes(messages.size());
    for (std::size_t r = 0; r < messages.size(); ++r) bytes[r] = messages[r].size();
    std::vector<std::uint64_t> out(layout(bytes, words, at), 0);
    for (std::size_t r = 0; r < messages.size(); ++r) {
      if (!messages[r].empty())
        std::memcpy(out.data() + at[r], messages[r].data(), messages[r].size());
    }
    return out;
  }
  static std::vector<Bytes> unpack(const std::vector<std::uint64_t>& all,
                                   const std::vector<std::uint64_t>& bytes,
                                   const std::vector<int>& at) {
    std::vector<Bytes> out(bytes.size());
    for (std::size_t r = 0; r < bytes.size(); ++r) {
      out[r].resize(bytes[r]);
      if (bytes[r] > 0) std::memcpy(out[r].data(), all.data() + at[r], bytes[r]);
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
